#pragma once
// What a later stage (contact) adds to the analysis system, through one small interface: extra
// unknowns appended after the displacement dofs (contact multipliers), and its share of the
// residual and of the tangent. The analysis knows nothing else about it.

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <compare>
#include <string>
#include <vector>

namespace mortise {

/// The discrete part of a contribution's state at an evaluation, which selects the piece of its
/// piecewise smooth residual: `flags`, switches across which the residual stays continuous (the
/// contact active set, on or off per control point: the augmented Lagrangian is C1), and
/// `branches`, choices across which it jumps (the master piece that carries each slave point,
/// handed over beyond the kink hysteresis). Newton's line search lets an update through that
/// changes it, and halves a trial whose branches changed (static_solver.hpp).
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

  struct Evaluation {
    int iteration = 0; ///< Newton iteration within the step (0: the step's first)
    double time = 0.0; ///< pseudo-time of the step's target
    /// The previous evaluation was rejected (a line search's trial, or a predictor started
    /// again): this one replaces it, so a contribution that keeps a history (the master pieces
    /// of its slave points, say) starts again from the evaluation before it. Otherwise the
    /// previous evaluation is the iterate this one's update started from, and its history holds.
    bool replaces_last = false;
  };
  /// Adds the residual (to R, size: all unknowns) and, if K is given, the tangent entries at the
  /// state x (displacements, then every contribution's unknowns; its own start at `first`).
  /// Entries may couple any unknowns: the solver rebuilds the pattern when it changes.
  virtual void add(const Eigen::VectorXd& x, int first, const Evaluation& at, Eigen::VectorXd& R,
                   std::vector<Eigen::Triplet<double>>* K) = 0;

  /// The discrete part of the state of the last evaluation.
  virtual DiscreteState discrete_state() const { return {}; }

  /// Whether the last evaluation may be accepted as converged. False if the contribution held
  /// part of its discrete state against its own rule there (the contact points it kept from
  /// cycling): it then lets go of them, and the solver evaluates again at the same state.
  virtual bool settled() { return true; }

  /// Where a history is kept: at the last converged state, or at a continuation's last state
  /// along the path.
  enum class HistorySlot { converged, path };
  /// Keeps the history its next evaluation would start from (the master pieces of its slave
  /// points, say), and goes back to it: StaticSolver keeps it at each converged state, where its
  /// continuation past a fold and its relaxation start (not from the attempts that failed), and
  /// at each state along the path, so that an increment that fails leaves no trace in the next.
  virtual void save_history(HistorySlot) {}
  virtual void restore_history(HistorySlot) {}

  /// One line on the state of the last evaluation for the Newton printout (e.g. active points).
  virtual std::string status() const { return {}; }
};

} // namespace mortise
