#include "analysis/load_stepper.hpp"

#include "analysis/arc_length_continuation.hpp"
#include "analysis/newton_solver.hpp"
#include "analysis/relaxation.hpp"

#include "core/error.hpp"

#include <chrono>
#include <sstream>

namespace mortise {

double increment_end(double time, double dt, double target, double nominal) {
  return time + dt >= target - 1e-9 * nominal ? target : time + dt;
}

namespace {

/// One step of the stepper, from the path's state to `target`: its increments, cutbacks and
/// fallbacks (LoadStepper::run runs one per step; `dt`, the next increment, goes on between
/// steps).
class Step {
public:
  Step(const NewtonSettings& settings, NonlinearProblem& problem, PathState& path,
       const IterationMonitor& monitor, int step, int n_steps, double& dt)
      : settings_(settings), problem_(problem), path_(path), monitor_(monitor), step_(step),
        n_steps_(n_steps), nominal_(1.0 / n_steps), target_(static_cast<double>(step) / n_steps),
        dt_(dt) {}

  /// The step's record: converged, or the failed attempt with why (the fallbacks' too).
  StepRecord run() {
    StepRecord last;
    // (a continuation's state beyond the step's end is brought back to it by a solve)
    while (path_.t != target_ || from_path_) {
      const bool back = path_.t > target_;
      const double t = back ? target_ : increment_end(path_.t, dt_, target_, nominal_);
      if (monitor_.shows(Verbosity::normal))
        monitor_.log << "step " << step_ << "/" << n_steps_ << "  t = " << t
                     << (cutbacks_ ? "  (cut back " + std::to_string(cutbacks_) + "x)" : "")
                     << (back ? "  (back from the path's state at t = " + std::to_string(path_.t) +
                                    ")"
                              : "")
                     << "\n";
      StepRecord attempt = NewtonSolver(settings_).solve(problem_, path_, t, monitor_);
      from_path_ = from_path_ && !attempt.converged;
      seconds_ += attempt.seconds;
      if (attempt.converged) {
        last = attempt;
        substeps_.push_back(static_cast<int>(attempt.iterations.size()) - 1);
        if (static_cast<int>(attempt.iterations.size()) <= settings_.easy_iterations)
          dt_ = std::min(nominal_, 2 * dt_);
        continue;
      }
      if (monitor_.shows(Verbosity::normal))
        monitor_.log << "  step " << step_ << " failed at t = " << t << ": " << attempt.failure
                     << "\n";
      const bool exhausted = back || attempt.fatal || ++cutbacks_ > settings_.max_cutbacks;
      if (!exhausted) {
        dt_ = (t - path_.t) / 2; // (dt may have grown past the increment that failed)
        continue;
      }
      if (!back && !attempt.fatal && continue_past_fold(t, attempt))
        continue;
      if (!back && !attempt.fatal && !attempt.interrupted && relax(last, attempt))
        continue;
      return failed(attempt, back);
    }
    finish(last);
    last.cutbacks = all_cutbacks_ + cutbacks_;
    return last;
  }

private:
  /// Past a fold: along the path until it passes t at a stable state; true if it did.
  bool continue_past_fold(double t, StepRecord& attempt) {
    if (settings_.max_arc_increments <= 0 || continuations_ >= settings_.max_continuations ||
        path_.t_before < 0)
      return false;
    ++continuations_;
    if (monitor_.shows(Verbosity::normal))
      monitor_.log << "  step " << step_ << ": continued along the path from t = " << path_.t
                   << " (arc length)\n";
    const auto clock = std::chrono::steady_clock::now();
    const double from = path_.t;
    const ContinuationResult path =
        ArcLengthContinuation(settings_).run(problem_, path_, t, target_, nominal_, monitor_);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - clock).count();
    substeps_.insert(substeps_.end(), path.iterations.begin(), path.iterations.end());
    arc_increments_ += static_cast<int>(path.iterations.size());
    if (path.passed) {
      restart_after_fallback();
      from_path_ = true;
      return true;
    }
    std::ostringstream what;
    what << "; continued along the path from t = " << from << " for " << path.iterations.size()
         << " increments (t from " << path.lowest << " to " << path.highest
         << "), without passing t = " << std::to_string(t) << ": " << path.failure;
    continued_ += what.str();
    if (path.interrupted)
      attempt.interrupted = true;
    return false;
  }

  /// The last resort: damped updates down the energy to a stable state at the step's end.
  bool relax(StepRecord& last, StepRecord& attempt) {
    if (settings_.max_relaxation_iterations <= 0 || relaxations_ >= settings_.max_continuations)
      return false;
    ++relaxations_;
    if (monitor_.shows(Verbosity::normal))
      monitor_.log << "  step " << step_ << ": relaxed to t = " << target_
                   << " from t = " << path_.t << " (damped updates)\n";
    StepRecord relaxed = Relaxation(settings_).relax(problem_, path_, target_, monitor_);
    seconds_ += relaxed.seconds;
    const int updates = std::max(0, static_cast<int>(relaxed.iterations.size()) - 1);
    relaxation_iterations_ += updates;
    if (relaxed.converged) {
      restart_after_fallback();
      last = relaxed;
      return true;
    }
    continued_ += "; relaxed to t = " + std::to_string(target_) + " for " +
                  std::to_string(updates) + " damped updates: " + relaxed.failure;
    if (relaxed.interrupted)
      attempt.interrupted = true;
    return false;
  }

  void restart_after_fallback() {
    all_cutbacks_ += cutbacks_ - 1;
    cutbacks_ = 0;
    dt_ = nominal_;
  }

  StepRecord failed(StepRecord& attempt, bool back) {
    if (attempt.unstable_directions > 0 && !attempt.fatal) {
      std::ostringstream why;
      why << "; the tangent at the start of the last increment (from the state converged at t = "
          << path_.t << ") has " << attempt.unstable_directions
          << " negative eigenvalue(s) beyond the contact multipliers: that equilibrium is "
             "unstable, and the discrete problem's path folds or branches near it, which smaller "
             "increments do not pass";
      attempt.failure += why.str();
    }
    if (back)
      attempt.failure = "the solve back to the step's end from the path's state at t = " +
                        std::to_string(path_.t) + " did not converge: " + attempt.failure;
    attempt.failure += continued_;
    finish(attempt);
    attempt.cutbacks = all_cutbacks_ + (attempt.fatal || back ? cutbacks_ : cutbacks_ - 1);
    return attempt;
  }

  /// What the stepper records of the step, over all its attempts.
  void finish(StepRecord& record) const {
    record.step = step_;
    record.substep_iterations = substeps_;
    record.arc_increments = arc_increments_;
    record.relaxation_iterations = relaxation_iterations_;
    record.seconds = seconds_;
    record.times = phase_times() - at_start_;
  }

  const NewtonSettings& settings_;
  NonlinearProblem& problem_;
  PathState& path_;
  const IterationMonitor& monitor_;
  const int step_, n_steps_;
  const double nominal_, target_;
  double& dt_;
  const PhaseTimes at_start_ = phase_times();
  int cutbacks_ = 0;      ///< since the step's start or its last fallback
  int all_cutbacks_ = 0;  ///< in the step
  int continuations_ = 0; ///< past a fold, in the step
  int arc_increments_ = 0;
  int relaxations_ = 0, relaxation_iterations_ = 0;
  double seconds_ = 0.0;
  std::vector<int> substeps_; ///< the iterations of each converged solve of the step
  std::string continued_;     ///< what the fallbacks did, for a failure's message
  bool from_path_ = false;    ///< the state is a continuation's (no solve has reported it)
};

} // namespace

StepRecord LoadStepper::run(NonlinearProblem& problem, PathState& path, int n_steps,
                            const std::function<void(const StepRecord&)>& on_step,
                            const IterationMonitor& monitor) const {
  MORTISE_CHECK(n_steps >= 1, "the number of steps must be at least 1, got " << n_steps);
  double dt = 1.0 / n_steps;
  StepRecord last;
  for (int step = 1; step <= n_steps; ++step) {
    last = Step(settings_, problem, path, monitor, step, n_steps, dt).run();
    if (!last.converged)
      return last;
    on_step(last); // (which reports the step: one line per step, not one here and one there)
  }
  return last;
}

} // namespace mortise
