#pragma once
// Quasi-static solution by load or displacement steps (NewtonSettings: max_cutbacks,
// easy_iterations, max_continuations): n equal steps from t = 0 to 1, each a NewtonSolver solve.
// A step that fails (a residual that is not a number, an inverted element, too many
// iterations, divergence) is retried with half of its increment, up to max_cutbacks times;
// after an easy increment the next grows again (doubling, up to the nominal step). A fatal
// failure (a singular tangent at a solve's start: an unrestrained rigid body mode) does not
// depend on the step size and ends the run at once. A step that fails after every cutback is
// continued along its equilibrium path past the fold (ArcLengthContinuation; not on a run's
// first increment, where no path's direction is known), and the steps go on from the path's
// state (a state past the step's end is brought back to it by a Newton solve at the step's
// time); where that does not pass either, a Relaxation takes the state down the energy across
// the snap to a stable state at the step's end. At most max_continuations of each per step. A
// step that fails after all that from an unstable equilibrium (its tangent with more negative
// eigenvalues than constraint unknowns, where the linear solver counts them) says so.

#include "analysis/nonlinear_problem.hpp"
#include "analysis/solve_records.hpp"
#include "analysis/solver_settings.hpp"

#include <functional>

namespace mortise {

/// Where an increment of size dt from `time` ends within a step that ends at `target` (of size
/// `nominal`): at the target if it reaches it or falls short of it by less than 1e-9 of a step.
/// (Increments halved by cutbacks and doubled again add up to the target only up to rounding;
/// the sliver left, of the order of 1e-14, would be a Newton solve of its own.)
double increment_end(double time, double dt, double target, double nominal);

class LoadStepper {
public:
  explicit LoadStepper(const NewtonSettings& settings) : settings_(settings) {}

  /// Runs n_steps equal steps from `path`'s state (t = 0) to t = 1. After every converged step
  /// `on_step` is called (write outputs there). Stops at the first step that fails after its
  /// cutbacks and fallbacks and returns its record (converged = false); otherwise the last
  /// step's. The records' substep_iterations, arc_increments, relaxation_iterations, seconds and
  /// times are the step's, over all its attempts.
  StepRecord run(NonlinearProblem& problem, PathState& path, int n_steps,
                 const std::function<void(const StepRecord&)>& on_step,
                 const IterationMonitor& monitor) const;

private:
  const NewtonSettings& settings_;
};

} // namespace mortise
