#include "analysis/arc_length_continuation.hpp"

#include "analysis/line_search.hpp"
#include "analysis/newton_solver.hpp"

#include "core/error.hpp"

#include <cmath>
#include <iomanip>

namespace mortise {

namespace {

/// The state of one continuation, its steps as methods (ArcLengthContinuation::run runs them).
class Continuation {
public:
  Continuation(const NewtonSettings& settings, NonlinearProblem& problem, PathState& path,
               double beyond, double end, double nominal, const IterationMonitor& monitor)
      : settings_(settings), problem_(problem), path_(path), monitor_(monitor), beyond_(beyond),
        end_(end), nominal_(nominal), n_(problem.n_primary()), n_total_(problem.n_unknowns()),
        line_search_(settings, false) {
    result_.lowest = result_.highest = path.t;
  }

  ContinuationResult run() {
    if (path_.t_before < 0 || path_.x_before.size() != path_.x.size()) {
      result_.failure = "no earlier converged state gives the path's direction";
      return result_;
    }
    x_before_ = path_.x_before;
    x_ = path_.x;
    t_before_ = path_.t_before;
    t_ = path_.t;
    problem_.restore_history(path_.history); // (the converged state's, not the failed attempts')
    if (t_before_ > t_) { // (a solve back from a continuation's state: on towards it)
      x_before_ = 2 * x_ - x_before_;
      t_before_ = 2 * t_ - t_before_;
    }
    // The first length: the secant's, scaled to the time of the increment that failed.
    ds_ = length(x_ - x_before_) * std::min(1.0, (beyond_ - t_) / (t_ - t_before_));
    const double ds_min = 1e-4 * ds_;
    while (increments_ < settings_.max_arc_increments) {
      if (monitor_.stop()) {
        result_.interrupted = true;
        return give_up("interrupted");
      }
      const double span = length(x_ - x_before_);
      if (!(span > 0))
        return give_up("the last two states are the same: no direction for the path");
      const std::any history = problem_.committed_history(); // (the path's last state)
      const std::string why = increment(span);
      if (!why.empty()) {
        problem_.restore_history(history);
        if (monitor_.shows(Verbosity::verbose))
          monitor_.log << "      path increment " << increments_ + 1 << " failed (" << why
                       << "): its length halved\n";
        ds_ /= 2;
        if (ds_ < ds_min)
          return give_up(why);
        continue;
      }
      if (passed())
        return result_;
    }
    return give_up("not past t = " + std::to_string(beyond_) + " at a stable state in " +
                   std::to_string(settings_.max_arc_increments) + " increments");
  }

private:
  double length(const Eigen::VectorXd& v) const { return v.head(n_).stableNorm(); }

  ContinuationResult give_up(const std::string& why) {
    problem_.restore_history(path_.history);
    result_.failure = why;
    return result_;
  }

  /// The prescribed unknowns at s and their rate, and the loads' rate (one-sided differences:
  /// the time functions are piecewise linear).
  void motion_and_rates_at(double s) {
    const double h = 1e-7;
    motion_ = problem_.prescribed(s);
    const PrescribedMotion later = problem_.prescribed(s + h);
    g_rate_ = Eigen::VectorXd::Zero(n_total_);
    for (int d = 0; d < n_; ++d)
      if (motion_.flags[d])
        g_rate_[d] = (later.values[d] - motion_.values[d]) / h;
    f_rate_ = (problem_.external_loads(s + h) - problem_.external_loads(s)) / h;
  }

  /// One increment along Riks' normal plane d . (x - x_n) = ds from the predictor x_n + ds d:
  /// empty if it converged within the step (y_, s_), else why not.
  std::string increment(double span) {
    d_ = (x_ - x_before_) / span;
    const double d_t = (t_ - t_before_) / span;
    if (std::abs(d_t) * ds_ > nominal_) // (at most a step's time per increment)
      ds_ = nominal_ / std::abs(d_t);
    problem_.begin_increment();
    y_ = x_ + ds_ * d_;
    s_ = t_ + ds_ * d_t;
    r0_ = 0.0;
    iteration_ = 0;
    negative_ = -1;
    line_search_.begin_solve(0.0);
    while (true) {
      motion_and_rates_at(s_);
      for (int k = 0; k < n_; ++k)
        if (motion_.flags[k])
          y_[k] = motion_.values[k];
      const ResidualEvaluation at = problem_.evaluate(y_, s_, motion_, r_);
      if (!at.valid) {
        if (iteration_ == 0 || !line_search_.can_backtrack())
          return at.why;
        shorten(at); // (nothing saw this state)
        continue;
      }
      if (!std::isfinite(at.norm))
        return "the residual is not a number";
      if (iteration_ > 0 && line_search_.can_backtrack() && !line_search_.passes(at)) {
        shorten(at); // (a rejected trial leaves no trace)
        continue;
      }
      if (iteration_ == 0)
        r0_ = at.norm;
      if (monitor_.shows(Verbosity::verbose))
        monitor_.log << "      path increment " << increments_ + 1 << ", iteration " << iteration_
                     << ": t = " << std::setprecision(7) << s_ << std::setprecision(6)
                     << ", |r| = " << scientific(at.norm)
                     << (line_search_.step() < 1
                             ? ", step length " + std::to_string(line_search_.step())
                             : "")
                     << "  " << at.status << "\n";
      if (iteration_ > 0 && (at.norm <= settings_.residual_tolerance * r0_ ||
                             at.norm <= at.floor(settings_.force_tolerance))) {
        if (!problem_.release_held()) {
          problem_.accept();
          return overshoot();
        }
        continue; // (evaluated again at the same state: what it held let go)
      }
      if (iteration_ == settings_.max_iterations)
        return "no convergence in " + std::to_string(iteration_) +
               " iterations, |r| = " + scientific(at.norm);
      if (const std::string why = correct(at); !why.empty())
        return why;
    }
  }

  /// The last correction halved (LineSearch without its quadratic model).
  void shorten(const ResidualEvaluation& at) {
    const double step = line_search_.backtrack(at);
    y_ = y_start_ + step * correction_;
    s_ = s_start_ + step * correction_t_;
  }

  /// Past the step's end: shorter, to stop within the step (the path crosses t in between), up
  /// to 8 times; then the caller solves back to the step's end.
  std::string overshoot() {
    if (s_ > end_ && ++overshoots_ <= 8)
      return "past the step's end";
    return {};
  }

  /// The bordered Newton correction of (y, s) from the trial just evaluated; empty, or why not.
  std::string correct(const ResidualEvaluation& at) {
    const double plane = d_.head(n_).dot((y_ - x_).head(n_)) - ds_;
    problem_.accept();
    SparseMatrix& K = problem_.tangent();
    // K a = -r, K b = -dr/dt (the prescribed motion's rate through K, the loads'), the increment
    // of t from the linearised plane d . (a + dt b + g' dt) = -plane.
    Eigen::VectorXd rate = K * g_rate_ - f_rate_;
    for (int k = 0; k < n_; ++k)
      if (motion_.flags[k])
        rate[k] = 0.0;
    eliminate_dofs(K, motion_.flags);
    LinearSolver& solver = problem_.linear_solver();
    try {
      solver.factorize(K);
    } catch (const Error& e) {
      return e.what();
    }
    negative_ = solver.negative_pivots();
    if (iteration_ == 0) // (as Newton's r_0: with the load of the predicted time increment)
      r0_ = std::max(r0_, problem_.residual_norm(rate) * std::abs(s_ - t_));
    line_search_.set_first_residual(r0_);
    const Eigen::VectorXd a = solver.solve(-r_), b = solver.solve(-rate);
    problem_.linear_solves += 2;
    correction_ = a;
    Eigen::VectorXd b_free = b;
    for (int k = 0; k < n_; ++k)
      if (motion_.flags[k])
        correction_[k] = b_free[k] = 0.0;
    const double slope = d_.head(n_).dot(b_free.head(n_) + g_rate_.head(n_));
    correction_t_ = -(plane + d_.head(n_).dot(correction_.head(n_))) / slope;
    correction_ += correction_t_ * b_free;
    if (!correction_.allFinite() || !std::isfinite(correction_t_))
      return "the bordered system is singular";
    y_start_ = y_;
    s_start_ = s_;
    line_search_.begin_update(at.norm, at.state);
    y_ += correction_;
    s_ += correction_t_;
    ++iteration_;
    return {};
  }

  /// After a converged increment: the path moves on; true where it has passed (above).
  bool passed() {
    problem_.commit();
    ++increments_;
    result_.iterations.push_back(iteration_);
    result_.lowest = std::min(result_.lowest, s_);
    result_.highest = std::max(result_.highest, s_);
    x_before_ = x_;
    t_before_ = t_;
    x_ = y_;
    t_ = s_;
    if (iteration_ <= settings_.easy_iterations)
      ds_ *= 2;
    // Stable: no negative eigenvalue beyond one per constraint unknown (the last factorization,
    // one Newton correction before the converged state).
    const bool stable = negative_ < 0 || negative_ - (n_total_ - n_) <= 0;
    const bool past_fold = unstable_seen_;
    unstable_seen_ = unstable_seen_ || !stable;
    if (monitor_.shows(Verbosity::normal))
      monitor_.log << "    path increment " << increments_ << ": t = " << std::setprecision(7) << t_
                   << std::setprecision(6) << " in " << iteration_ << " iterations"
                   << (negative_ >= 0 ? (stable ? ", stable" : ", unstable") : "") << "\n";
    // The end: a stable state past the failed increment's end, or the first stable state after
    // an unstable one, wherever its time: the start of the next stable branch (the S of a snap:
    // unstable going back, stable going forward again), which the steps can follow forward. (A
    // stable state reached going back, past a corner of the piecewise smooth path, would lead
    // the path to retrace the history.)
    if (stable && (t_ > beyond_ || past_fold)) {
      advance_path(problem_, path_, x_before_, t_before_, x_, t_, motion_.flags);
      result_.passed = true;
      return true;
    }
    return false;
  }

  const NewtonSettings& settings_;
  NonlinearProblem& problem_;
  PathState& path_;
  const IterationMonitor& monitor_;
  const double beyond_, end_, nominal_;
  const int n_, n_total_;
  ContinuationResult result_;
  LineSearch line_search_;
  PrescribedMotion motion_;
  Eigen::VectorXd x_before_, x_, d_, g_rate_, f_rate_, r_;
  double t_before_ = 0.0, t_ = 0.0, ds_ = 0.0;
  int increments_ = 0, overshoots_ = 0;
  bool unstable_seen_ = false; ///< the path has passed a fold
  // The increment being solved: (y, s), and the last correction, (y, s) = (y_start, s_start) +
  // step (correction, correction_t).
  Eigen::VectorXd y_, y_start_, correction_;
  double s_ = 0.0, s_start_ = 0.0, correction_t_ = 0.0, r0_ = 0.0;
  int iteration_ = 0, negative_ = -1;
};

} // namespace

ContinuationResult ArcLengthContinuation::run(NonlinearProblem& problem, PathState& path,
                                              double beyond, double end, double nominal,
                                              const IterationMonitor& monitor) const {
  return Continuation(settings_, problem, path, beyond, end, nominal, monitor).run();
}

} // namespace mortise
