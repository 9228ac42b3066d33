#pragma once
// Stage 3 of the contact pipeline (search -> projection -> enforcement): the mortar-type
// augmented Lagrangian of De Lorenzis, Wriggers and Zavarise (2012), formulation.md sect. 4-7.
//
// One multiplier lambda_A per slave control point (AL); weighted gaps g_NA (42); active set from
// lambda_hat_A = lambda_A + eps_N g_NA <= 0 (41); residual (48)-(51); consistent tangent, main
// part (61)-(66) and geometric part (70)-(71). The penalty variant (sect. 7) is the same
// kinematics with lambda_A = 0 and no multiplier unknowns.
//
// Slave points that do not project (formulation.md sect. 5), the rule used here: a slave Gauss
// point whose projection is `outside` every master surface, `failed`, or `far` from the master
// (no facet within the search margin) is left out of both integrals of (42) for its control
// points, so A_A is replaced by the projected area A'_A = int_projected R_A dGamma in every
// active term; a control point with no projected Gauss point (A'_A = 0) is inactive, and its
// multiplier equation -lambda_A A_A / eps_N = 0 (48) uses the full area A_A (the mean area where
// A_A <= 0: Lagrange corner functions at a collapsed pole). (A far point once made its whole
// control point inactive, even where the rest of its support penetrated.)
//
// C0 masters (Lagrange, N1, repeated knots, several patches): a slave point whose nearest master
// point lies on an edge between two pieces projects onto that edge point (master_surface.hpp);
// its geometric tangent is the second variation of the distance to the edge
// (kink_second_variation), with 1/g taken at |g| >= 1e-3 of the largest slave facet. Each slave
// Gauss point remembers the piece that carried it at the last evaluation (of any step or
// attempt) and stays on it, continued across its shared edges, within `kink_hysteresis`
// (MasterConfiguration::project): the residual is then smooth along Newton's iterates near a
// kink, and a point changes pieces only after moving that far, so it cannot cycle between them.
//
// Growth of a contact zone from nothing (`ContactPair::growth_limit`): a step whose first
// iterate has no active point (a cold start, with or without `initial_gap`) takes, at each
// evaluation, only the deepest of the points that (41) switches on: lambda_hat_A <= 0.7 times the
// smallest lambda_hat_A among them. A solve with too small a zone lets the surface just outside
// it penetrate; taken all at once, those points hold the outer rings in tension, and (41) then
// releases one ring per iteration (the lever of the elastic surface keeps the next ring
// pressed): 10 iterations on the Hertz mesh with u = 160 graded. Taking the deepest first does
// not overshoot (4 iterations). Its mirror (`ContactPair::release_limit`): of the points that
// (41) switches off in such a step, only the most tensile, lambda_hat_A >= 0.7 times the largest
// lambda_hat_A among them, are let go. A first solve whose zone is too large (a prescribed
// motion that pushes a body deep into another: the ring's first step, Table 1) closes every
// penetrating point exactly and holds the outer ones in tension; letting all of them go at once
// leaves too small a zone, whose points (41) then lets go of in turn (the ring at 0.035:
// 18 -> 8 -> 0 active, then inverted slab elements and no convergence; with the limit 18 -> 16
// -> 14 ... 16 active, converged in 8 iterations). The converged state obeys (41): the limits
// only withhold points that the next evaluation offers again, and neither withholds the extreme
// point of its kind, whose switch the residual then shows.
//
// Open supports (`ContactPair::open_support`, on for Lagrange slaves, off for NURBS: the scene's
// default): a control point is active only if its support has been touched in the step:
// some projected Gauss point of its support had g_N <= 0 at the step's start or at an
// evaluation since. With NURBS (R_A >= 0) this follows from g_NA <= 0, but not from (41) during
// the iterations (lambda_A < 0 with g_NA > 0), where it would drop points (41) keeps; the
// interpolatory Lagrange functions have negative lobes, so that next to a large element g_NA
// can be negative where the surface is open everywhere (a phantom contact ring on the graded
// Hertz mesh with L2): those points stay inactive. A support once touched stays so until the
// step ends: the rule switches the contact force of a point with lambda_hat_A != 0 on or off,
// a jump in the residual, and a rule on the current gaps alone lets the points at the edge of a
// contact zone, whose gaps hover about 0, jump on and off for ever (an L2 die on an L2 slab).
// A bound of 1% of the support instead made the coarse Hertz L2 start cycle into a singular
// tangent.

// Anti-cycling (`ContactPair::hold_after`): the semi-smooth Newton of (41) lets a control point
// whose lambda_hat_A hovers about 0 switch on and off from iterate to iterate (block ironing:
// the rows at the block's trailing edge, whose lambda_A and g_NA are both near 0), and each
// switch moves the rest. A point whose flag has changed twice in a Newton solve keeps its flag
// (it is `held`, shown in the status line) while the others settle; once |r| is small
// (NewtonSettings::release_tolerance) release_held() lets go of every held point, which then obeys
// (41) again and is not held again in that solve. The converged state obeys (41) everywhere.
// Block ironing with L2, short: 12 of 12 steps instead of 7 (BENCHMARKS.md, session 13).
//
// Every evaluation is a trial that continues the history (pieces, touched supports, active
// flags, switch counts) of the accepted iterate (SystemContribution's transactions): a line
// search's rejected trial leaves no trace, and a failed solve is rolled back to the committed
// state.

#include "analysis/system_contribution.hpp"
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
  double eps_N = 10.0;
  /// The enlargement of the master facet boxes for the search (default: twice the largest slave
  /// facet).
  double search_margin = 0.0;
  /// Starting contact: at a step's first Newton iteration, a pair with no active control point
  /// takes those with g_NA <= initial_gap as active (only for that iteration: the converged
  /// state obeys (41)). Without it, a body held only by contact has a singular first tangent
  /// (a load-controlled Hertz start: every g_NA > 0). Negative: off.
  double initial_gap = -1.0;
  /// Establishing contact (a step that starts with no active point of the pair, such as the cold
  /// start of a load-controlled body): of the control points that (41) would newly switch on at
  /// an evaluation, only those with lambda_hat_A <= growth_limit * (the smallest lambda_hat of
  /// them) are taken, the deepest new penetrations first; the others wait for the next
  /// evaluation. 0: off (every new point at once).
  double growth_limit = 0.7;
  /// The same for the points that (41) switches off in such a step: only those with
  /// lambda_hat_A >= release_limit * (the largest lambda_hat of them) are let go, the most
  /// tensile first. 0: off (every such point at once).
  double release_limit = 0.7;
  /// Off: the tangent has the main part only (for comparisons; the run then loses quadratic
  /// convergence on curved masters).
  bool geometric_tangent = true;
  /// Hysteresis at the C0 edges of a master (MasterConfiguration::project): a slave Gauss point
  /// stays on the piece that carried it at the last evaluation, continued across its shared
  /// edges, while its projection lies within this distance of that piece. Negative: 0.15 of
  /// the largest slave facet on a master of bilinear pieces (N1, L1), a tenth on curved pieces;
  /// 0: off (every evaluation takes the nearest piece).
  double kink_hysteresis = -1.0;
  /// The open-support rule (above): a control point is active only if its support was touched
  /// in the step. For slaves whose functions have negative lobes (Lagrange).
  bool open_support = false;
  /// Anti-cycling (above): a control point whose active flag has changed this many times in a
  /// Newton solve keeps it until the solve nears convergence. 0: off.
  int hold_after = 2;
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
  std::vector<ContactPair> pairs_;
  const DofMap& dofs_;
  std::vector<int> multiplier_offset_;
  int n_unknowns_ = 0;
  std::vector<ContactState> states_;
  /// What an evaluation of a pair leaves for the next (SystemContribution's transactions): per
  /// slave control point, whether some Gauss point of its support has been closed (g_N <= 0) in
  /// the solve (the open-support rule, above), its active flag (the growth limit's reference),
  /// the changes of that flag and whether it is held (anti-cycling) or was let go; per facet and
  /// Gauss point, the master piece that carried it (the kink hysteresis).
  struct History {
    std::vector<char> touched, active;
    std::vector<int> switches;  ///< per control point: changes of its active flag in the solve
    std::vector<char> held;     ///< kept against (41) by the anti-cycling rule
    std::vector<char> released; ///< let go by release_held() in the solve (not held again)
    bool establishing = false;  ///< the solve started with no active point (growth limits)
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

/// Current position of the slave Gauss points of facet f: (n_g^2 x 3).
Eigen::MatrixXd slave_points(const SlaveSurface& slave, int facet, const Eigen::VectorXd& x,
                             const DofMap& dofs);

} // namespace mortise
