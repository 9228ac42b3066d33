#pragma once
// Stage 3 of the contact pipeline (search -> projection -> enforcement): the mortar-type
// augmented Lagrangian of De Lorenzis, Wriggers and Zavarise (2012), formulation.md sect. 4-7.
//
// One multiplier lambda_A per slave control point (AL); weighted gaps g_NA (42); active set from
// lambda_hat_A = lambda_A + eps_N g_NA <= 0 (41), by the rules of active_set_policy.hpp;
// residual (48)-(51); consistent tangent, main part (61)-(66) and geometric part (70)-(71). The
// penalty variant (sect. 7) is the same kinematics with lambda_A = 0 and no multiplier unknowns.
//
// Slave points that do not project (formulation.md sect. 5): a slave Gauss point whose
// projection is `outside` every master surface, `failed`, or `far` from the master (no facet
// within the search margin) is left out of both integrals of (42) for its control points, so
// A_A is replaced by the projected area A'_A = int_projected R_A dGamma in every active term; a
// control point with no projected Gauss point (A'_A = 0) is inactive, and its multiplier
// equation -lambda_A A_A / eps_N = 0 (48) uses the full area A_A (the mean area where A_A <= 0:
// Lagrange corner functions at a collapsed pole).
//
// C0 masters (Lagrange, N1, repeated knots, several patches): a slave point whose nearest master
// point lies on an edge between two pieces projects onto that edge point (master_surface.hpp);
// its geometric tangent is the second variation of the distance to the edge
// (kink_second_variation), with 1/g taken at |g| >= 1e-3 of the largest slave facet. Each slave
// Gauss point stays on the piece that carried it at the trial its iterate continues, continued
// across its shared edges, within `kink_hysteresis` (MasterConfiguration::project): the residual
// is then smooth along Newton's iterates near a kink, and a point changes pieces only after
// moving that far, so it cannot cycle between them.
//
// The history (the active-set rules' memory, the pieces) follows SystemContribution's
// transactions: a rejected trial leaves no trace; a failed solve is rolled back, but keeps the
// pieces where its last trial saw each point as the retry's start.

#include "analysis/system_contribution.hpp"
#include "contact/active_set_policy.hpp"
#include "contact/master_surface.hpp"
#include "contact/slave_surface.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace mortise {

enum class ContactMethod { augmented_lagrangian, penalty };

struct ContactPair {
  std::string name;
  SlaveSurface slave;
  MasterSurface master;
  ContactMethod method = ContactMethod::augmented_lagrangian;
  /// The contact modulus E* = (1/E_s + 1/E_m)^-1 of the slave's and a deformable master's largest
  /// Young's moduli (E_s for a rigid master): with the slave's facet size the pair's stiffness
  /// scale (contact_stiffness()), the unit of the default eps_N.
  double modulus = 1.0;
  /// The penalty parameter, > 0; 0: eps_N_relative x contact_stiffness() (set by MortarContact).
  double eps_N = 0.0;
  double eps_N_relative = 10.0;
  /// The enlargement of the master facet boxes for the search (default: twice the largest slave
  /// facet).
  double search_margin = 0.0;
  /// The rules that guide the active set (active_set_policy.hpp).
  ActiveSetSettings active_set;
  /// Off: the tangent has the main part only (for comparisons; the run then loses quadratic
  /// convergence on curved masters).
  bool geometric_tangent = true;
  /// Hysteresis at the C0 edges of a master (MasterConfiguration::project): a slave Gauss point
  /// stays on the piece that carried it at the last evaluation, continued across its shared
  /// edges, while its projection lies within this distance of that piece. Negative: 0.15 of
  /// the largest slave facet on a master of bilinear pieces (N1, L1), a tenth on curved pieces;
  /// 0: off (every evaluation takes the nearest piece).
  double kink_hysteresis = -1.0;
};

/// The state of a pair at the last evaluation, per slave control point and in total.
struct ContactState {
  Eigen::VectorXd weighted_gap;   ///< g_NA (42); 0 where nothing projects
  Eigen::VectorXd projected_area; ///< A'_A
  Eigen::VectorXd multiplier;     ///< lambda_A (AL unknowns; penalty: 0)
  Eigen::VectorXd lambda_eff;     ///< lambda_hat_A on the active set, else 0 (18)
  std::vector<char> active;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(); ///< total contact force on the slave
  int n_active = 0;
  int n_projected = 0, n_outside = 0, n_far = 0, n_failed = 0; ///< slave Gauss points
};
// (The contact pressure on the slave surface is p = -sum_A R_A lambda_eff_A: the multipliers
// interpolated like the geometry, contact/io/contact_results.hpp.)

class MortarContact final : public SystemContribution {
public:
  /// `dofs`: the displacement dofs of the system (borrowed).
  MortarContact(std::vector<ContactPair> pairs, const DofMap& dofs);

  int n_unknowns() const override { return n_unknowns_; }
  void begin_increment() override;
  void evaluate(const Eigen::VectorXd& x, int first, double time, Eigen::VectorXd& R,
                std::vector<Eigen::Triplet<double>>* K) override;
  void accept() override;
  void commit() override;
  void roll_back() override;
  bool release_held() override;
  std::any committed_history() const override { return committed_; }
  void restore_history(const std::any& history) override;
  std::string status() const override;
  /// At each pair's multipliers the larger of the two stiffnesses that turn a gap into a pressure,
  /// eps_N (the augmentation (41)) and the bodies' contact_stiffness(): the rows g_NA A'_A and
  /// -lambda_A A_A / eps_N (48) are volumes, times it forces (with eps_N: the two terms of
  /// lambda_hat_A A_A, whose sign decides the active set) in the units of the bulk's.
  Eigen::VectorXd residual_weights() const override;
  /// Pair after pair: the active flags of the control points, and the master piece of each
  /// slave Gauss point (-1: none, on the edge of a convex kink or not projected).
  DiscreteState discrete_state() const override;

  const std::vector<ContactPair>& pairs() const { return pairs_; }
  const std::vector<ContactState>& states() const { return states_; }
  /// Where the multipliers of pair k start among this contribution's unknowns (-1: penalty).
  int multiplier_offset(int k) const { return multiplier_offset_[k]; }
  /// How many times a master configuration was built (once per pair) and moved to a new
  /// configuration (a deformable master's, at every evaluation after the first).
  int n_master_builds() const { return n_master_builds_; }
  int n_master_refits() const { return n_master_refits_; }

private:
  /// The master's configuration at x (built once, a body's moved to x).
  const MasterConfiguration& master_at(int k, const Eigen::VectorXd& x);
  /// evaluate() for pair k.
  void evaluate_pair(int k, const Eigen::VectorXd& x, int first, Eigen::VectorXd& R,
                     std::vector<Eigen::Triplet<double>>* K);

  std::vector<ContactPair> pairs_;
  const DofMap& dofs_;
  std::vector<int> multiplier_offset_;
  int n_unknowns_ = 0;
  std::vector<ContactState> states_;
  /// What an evaluation of a pair leaves for the next (SystemContribution's transactions): the
  /// active-set rules' memory (active_set_policy.hpp), and per facet and Gauss point the master
  /// piece that carried it (the kink hysteresis).
  struct History {
    ActiveSetMemory active_set;
    std::vector<std::vector<MasterPiece>> pieces;
  };
  /// Per pair: the committed state, the accepted iterate that a trial continues, and the last
  /// trial.
  std::vector<History> committed_, accepted_, trial_;
  bool first_trial_ = true; ///< no trial accepted since the solve began (begin_increment())
  /// Per pair: the entries of (62)-(64) that any active set can have among the slave's dofs
  /// (the dofs of the facets of each control point's support, pairwise) and with its
  /// multipliers (dof, control point). Emitted as zeros at every assembly, so that the tangent
  /// keeps one pattern, and one symbolic factorization, whatever the active set (for a rigid
  /// master all of it; a body master's dofs join the pattern as the slave slides over it).
  struct SlaveCoupling {
    std::vector<std::pair<int, int>> dof_pairs, multiplier;
  };
  std::vector<SlaveCoupling> slave_coupling_;
  /// Per pair: its master's configuration (boxes, extraction, search tree), built once.
  std::vector<std::unique_ptr<MasterConfiguration>> masters_;
  int n_master_builds_ = 0, n_master_refits_ = 0;
};

/// The contact stiffness E* / h of a pair (a stress per length): E* its `modulus`, h the diagonal
/// of the largest slave facet (SlaveSurface::largest_facet).
double contact_stiffness(const ContactPair& pair);

/// Current position of the slave Gauss points of facet f: (n_g^2 x 3).
Eigen::MatrixXd slave_points(const SlaveSurface& slave, int facet, const Eigen::VectorXd& x,
                             const DofMap& dofs);

} // namespace mortise
