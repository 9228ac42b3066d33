#pragma once
// What a later stage (contact) adds to the analysis system: extra unknowns appended after the
// displacement dofs (contact multipliers), and its share of the residual and of the tangent. The
// analysis knows nothing else about it.
//
// A contribution may keep a history (the master piece that carries each contact point, the
// points it holds against cycling). The solver drives it through explicit transactions, and a
// contribution never sees an iteration counter:
//
//   begin_increment()   a solve starts from the committed state
//   evaluate(...)       a trial at x, continuing the accepted iterate's history; it changes no
//                       history, so a rejected trial (a line search's) leaves no trace
//   accept()            the last trial becomes the iterate that the next trial continues
//   commit()            the accepted iterate becomes the committed state (a converged solve)
//   roll_back()         back to the committed state (a failed solve, retried with a smaller
//                       increment); a contribution may keep what only guides its next trials
//   release_held()      near convergence: let go of what the last trial held against the
//                       contribution's own rules; the solver then evaluates again from the same
//                       accepted iterate
//
// committed_history() and restore_history() copy the committed state out and back, for a caller
// that commits along a path (continuation) and may have to return to where the path started.

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <any>
#include <compare>
#include <string>
#include <vector>

namespace mortise {

/// The discrete part of a contribution's state at an evaluation, which selects the piece of its
/// piecewise smooth residual: `flags`, switches across which the residual stays continuous (the
/// contact active set, on or off per control point: the augmented Lagrangian is C1), and
/// `branches`, choices across which it jumps (the master piece that carries each slave point).
/// Newton's line search lets an update through that changes it, and halves a trial whose
/// branches changed (static_solver.hpp).
struct DiscreteState {
  std::vector<char> flags;
  std::vector<int> branches;
  auto operator<=>(const DiscreteState&) const = default;
  void append(const DiscreteState& other) {
    flags.insert(flags.end(), other.flags.begin(), other.flags.end());
    branches.insert(branches.end(), other.branches.begin(), other.branches.end());
  }
};

class SystemContribution {
public:
  virtual ~SystemContribution() = default;

  /// Number of unknowns of its own (0 for a penalty contact).
  virtual int n_unknowns() const = 0;

  /// A solve starts from the committed state: its first trial continues that state's history.
  /// (The transactions are no-ops for a contribution without history.)
  virtual void begin_increment() {}
  /// Adds the residual (to R, size: all unknowns) and, if K is given, the tangent entries at the
  /// state x (displacements, then every contribution's unknowns; its own start at `first`) at
  /// the pseudo-time `time`. Entries may couple any unknowns: the solver rebuilds the pattern
  /// when it changes. A trial: the history it continues is that of the accepted iterate.
  virtual void evaluate(const Eigen::VectorXd& x, int first, double time, Eigen::VectorXd& R,
                        std::vector<Eigen::Triplet<double>>* K) = 0;
  /// The last trial is the iterate that the next one continues.
  virtual void accept() {}
  /// The accepted iterate is the committed state.
  virtual void commit() {}
  /// Back to the committed state after a failed solve, which is retried with a smaller increment.
  /// What only guides the trials (a projection's starting piece) may be kept from the failed
  /// solve; restore_history() returns exactly.
  virtual void roll_back() {}
  /// Lets go of the discrete state that the last trial held against the contribution's own rules
  /// (the contact points kept from cycling); true if there was any, and the accepted iterate then
  /// continues without it (the solver evaluates again).
  virtual bool release_held() { return false; }

  /// A copy of the committed state, and its exact return (the start of a continuation or a
  /// relaxation from the last converged state).
  virtual std::any committed_history() const { return {}; }
  virtual void restore_history(const std::any&) {}

  /// The force per unit of each of its residual rows (size n_unknowns()), so that the solvers'
  /// norms add forces to forces whatever the units: a constraint's row is a length or a volume.
  virtual Eigen::VectorXd residual_weights() const { return Eigen::VectorXd::Ones(n_unknowns()); }

  /// The discrete part of the state of the last trial.
  virtual DiscreteState discrete_state() const { return {}; }
  /// One line on the state of the last trial for the Newton printout (e.g. active points).
  virtual std::string status() const { return {}; }
};

} // namespace mortise
