#pragma once
// The system r(x, t) = 0 that the nonlinear solvers (NewtonSolver, ArcLengthContinuation,
// Relaxation, LoadStepper) see: x the unknowns, primary ones first (the displacements), then
// the constraint unknowns of the contributions (contact multipliers, each one negative
// eigenvalue of a stable saddle point); t the pseudo-time of the prescribed motion and loads.
// AssembledSystem is the finite-element one; the tests have algebraic ones.
//
// The solvers eliminate the prescribed unknowns themselves (eliminate_dofs) and drive the
// problem's history through the transactions of SystemContribution (begin_increment,
// evaluate, accept, commit, roll_back, release_held).

#include "analysis/assembly.hpp"
#include "analysis/linear_solver.hpp"
#include "analysis/system_contribution.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <any>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace mortise {

/// What an evaluation of the residual found.
struct ResidualEvaluation {
  /// False where the state has no residual: an inverted element (`why` says which).
  bool valid = true;
  std::string why;
  /// |r| (NonlinearProblem::residual_norm) over the unknowns that are not prescribed; NaN unless
  /// every entry is finite.
  double norm = std::numeric_limits<double>::quiet_NaN();
  /// The force scale of the state (max(|f_ext|, |R_int|)), for the force floor of convergence.
  double scale = 0.0;
  /// The round-off of the residual's assembly, |r| of a state that is exactly in equilibrium:
  /// no solver asks for less.
  double roundoff = 0.0;
  std::string status;  ///< the contributions' one-line state (e.g. active contact points)
  DiscreteState state; ///< the discrete state that selects the residual's smooth piece
  bool usable() const { return valid && std::isfinite(norm); }
  /// The |r| that is converged whatever the first residual: the force floor, or the round-off.
  double floor(double force_tolerance) const { return std::max(force_tolerance * scale, roundoff); }
};

/// The prescribed unknowns at a time: a flag per unknown, and their values.
struct PrescribedMotion {
  std::vector<char> flags;
  Eigen::VectorXd values;
};

/// The prescribed increment from x: g(t) - x at the prescribed unknowns, 0 elsewhere.
inline Eigen::VectorXd prescribed_increment(const PrescribedMotion& motion,
                                            const Eigen::VectorXd& x) {
  Eigen::VectorXd increment = Eigen::VectorXd::Zero(x.size());
  for (int d = 0; d < x.size(); ++d)
    if (motion.flags[d])
      increment[d] = motion.values[d] - x[d];
  return increment;
}

/// The predictor's right-hand side -r - K du_p (K_ff du_f = -r_f - K_fp du_p, du_p the
/// prescribed increment), zero at the prescribed unknowns; K not yet eliminated.
inline Eigen::VectorXd predictor_rhs(const SparseMatrix& K, const Eigen::VectorXd& r,
                                     const Eigen::VectorXd& increment,
                                     const PrescribedMotion& motion) {
  Eigen::VectorXd rhs = -r;
  rhs -= K * increment;
  for (int d = 0; d < rhs.size(); ++d)
    if (motion.flags[d])
      rhs[d] = 0.0;
  return rhs;
}

class NonlinearProblem {
public:
  virtual ~NonlinearProblem() = default;

  /// All unknowns, and the primary ones among them (the first n_primary()).
  virtual int n_unknowns() const = 0;
  virtual int n_primary() const = 0;
  /// The size of the model (the diagonal of its bounding box): an update far larger than it
  /// comes from a singular tangent.
  virtual double size() const = 0;

  /// The norm in which the solvers measure a residual (size n_unknowns()): its rows weighted so
  /// that they add in one unit, the primary ones' (NaN unless every entry is finite).
  virtual double residual_norm(const Eigen::VectorXd& r) const {
    // (stableNorm's blockwise scaling can miss a NaN: 0 for (0, ..., 0, NaN))
    return r.allFinite() ? r.stableNorm() : std::numeric_limits<double>::quiet_NaN();
  }

  /// The prescribed unknowns at time t.
  virtual PrescribedMotion prescribed(double t) const = 0;
  /// The dead external loads at time t (over all unknowns), whose rate enters the continuation's
  /// bordered system.
  virtual Eigen::VectorXd external_loads(double t) const = 0;

  /// The residual r at (x, t), zero at the prescribed unknowns of `prescribed`, and the tangent
  /// dr/dx there (tangent()); out_of_balance() keeps the residual at the prescribed unknowns too
  /// (the reactions). A trial of the contributions' transactions.
  virtual ResidualEvaluation evaluate(const Eigen::VectorXd& x, double t,
                                      const PrescribedMotion& prescribed, Eigen::VectorXd& r) = 0;
  /// The tangent of the last evaluation over all unknowns (its prescribed rows and columns not
  /// yet eliminated: the solvers may change it in place, until the next evaluation).
  virtual SparseMatrix& tangent() = 0;
  virtual const Eigen::VectorXd& out_of_balance() const = 0;
  /// The linear solver of the tangent (its symbolic analysis kept while the pattern holds).
  virtual LinearSolver& linear_solver() = 0;

  /// The transactions of the problem's history (SystemContribution), and whether the last trial
  /// held anything against the contributions' rules (release_held() lets go of it).
  virtual void begin_increment() {}
  virtual void accept() {}
  virtual void commit() {}
  virtual void roll_back() {}
  virtual bool release_held() { return false; }
  /// A copy of the committed history and its exact return.
  virtual std::any committed_history() const { return {}; }
  virtual void restore_history(const std::any&) {}

  /// The linear solves made so far (the solvers count theirs here).
  int linear_solves = 0;
};

} // namespace mortise
