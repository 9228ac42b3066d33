#pragma once
// Continuation along the equilibrium path past a fold (NewtonSettings: max_arc_increments): the
// unknowns and the pseudo-time t, the prescribed unknowns at their values g(t), each increment a
// Newton solve of the equilibrium and Riks' normal plane d . (x - x_n) = ds (d the direction of
// the last increment, unit in the primary unknowns, prescribed ones included; ds first that of
// the last converged increment scaled to the failed one's time, halved after a failed
// increment, doubled after an easy one), by bordering: K a = -r, K b = -dr/dt with
// dr/dt = K g'(t) - f'(t), one factorization, and the LineSearch (halving) on the corrections.
// Where the path turns back (a fold: the solid snaps under the prescribed motion) t falls, and
// rises again on the next stable branch. It ends at the first state whose tangent is stable (no
// negative eigenvalue beyond the constraint unknowns, where the linear solver counts them) past
// the failed increment's end, or after an unstable one (the start of the next stable branch,
// wherever its time); or it fails after max_arc_increments increments, or when ds falls below
// 1e-4 of its start. The problem starts from the path's converged history, commits along the
// path, and returns to the converged history where the path does not pass.

#include "analysis/nonlinear_problem.hpp"
#include "analysis/solve_records.hpp"
#include "analysis/solver_settings.hpp"

#include <string>
#include <vector>

namespace mortise {

struct ContinuationResult {
  bool passed = false;
  std::vector<int> iterations;        ///< of each converged increment along the path
  double lowest = 0.0, highest = 0.0; ///< the range of t the path went through
  std::string failure;                ///< why it did not pass, if it did not
  bool interrupted = false;           ///< stopped on request (IterationMonitor::stop)
};

class ArcLengthContinuation {
public:
  explicit ArcLengthContinuation(const NewtonSettings& settings) : settings_(settings) {}

  /// From `path`'s converged state until the path passes `beyond` at a stable state, which
  /// becomes the converged state; an increment that would end past `end` (the step's) is
  /// shortened. `nominal`: the size of a step, the most an increment's t may change. Needs the
  /// state before the converged one (the path's direction).
  ContinuationResult run(NonlinearProblem& problem, PathState& path, double beyond, double end,
                         double nominal, const IterationMonitor& monitor) const;

private:
  const NewtonSettings& settings_;
};

} // namespace mortise
