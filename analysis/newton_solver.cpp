#include "analysis/newton_solver.hpp"

#include "analysis/line_search.hpp"

#include "core/error.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>

namespace mortise {

void advance_path(NonlinearProblem& problem, PathState& path, const Eigen::VectorXd& x_before,
                  double t_before, const Eigen::VectorXd& x, double t,
                  const std::vector<char>& constrained) {
  path.x_before = x_before; // (first: `x_before` may be path.x)
  path.t_before = t_before;
  path.x = x;
  path.t = t;
  path.out_of_balance = problem.out_of_balance();
  path.constrained = constrained;
  problem.commit();
  path.history = problem.committed_history();
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// The state of one Newton solve, its steps as methods (NewtonSolver::solve runs them).
class NewtonSolve {
public:
  NewtonSolve(const NewtonSettings& settings, NonlinearProblem& problem, PathState& path, double t,
              const IterationMonitor& monitor)
      : settings_(settings), problem_(problem), path_(path), monitor_(monitor), t_(t),
        motion_(problem.prescribed(t)), n_(problem.n_primary()), n_total_(problem.n_unknowns()),
        line_search_(settings, true) {
    record_.time = t;
    r_.resize(n_total_);
  }

  StepRecord run() {
    start();
    problem_.begin_increment();
    line_search_.begin_solve(0.0);
    while (iteration_ <= settings_.max_iterations) {
      if (monitor_.stop()) {
        record_.interrupted = true;
        return fail("interrupted", true);
      }
      at_ = problem_.evaluate(x_, t_, motion_, r_);
      if (iteration_ == 0 && extrapolated_ && !at_.usable()) { // start again from u_n
        x_ = path_.x;
        extrapolated_ = false;
        set_prescribed_increment();
        continue;
      }
      if (iteration_ > 0 && !released_ && line_search_.can_backtrack() &&
          !line_search_.passes(at_)) {
        backtrack();
        continue;
      }
      released_ = false;
      if (!at_.valid)
        return fail(at_.why);
      if (!std::isfinite(at_.norm))
        return fail("the residual is not a number");
      if (iteration_ > 0) {
        print(at_.norm);
        if (const std::optional<StepRecord> end = test_convergence())
          return *end;
        if (released_)
          continue;
      }
      if (const std::optional<StepRecord> end = update())
        return *end;
      if (released_)
        continue;
    }
    return fail("no convergence");
  }

private:
  /// The start: u_n, or the extrapolation of the last two converged states to t.
  void start() {
    x_ = path_.x;
    if (settings_.extrapolate && path_.has_secant()) {
      // Only while the prescribed motion goes on as before: its extrapolation within 10% of
      // its increment (not where an indentation turns into sliding).
      const Eigen::VectorXd trial =
          path_.x + (t_ - path_.t) / (path_.t - path_.t_before) * (path_.x - path_.x_before);
      double miss = 0.0, step = 0.0;
      for (int d = 0; d < n_; ++d)
        if (motion_.flags[d]) {
          miss += std::pow(motion_.values[d] - trial[d], 2);
          step += std::pow(motion_.values[d] - path_.x[d], 2);
        }
      if (miss <= 0.01 * step) {
        x_ = trial;
        extrapolated_ = true;
      }
    }
    set_prescribed_increment();
  }

  /// The prescribed increment from the start: the predictor's load through the tangent.
  void set_prescribed_increment() { increment_ = prescribed_increment(motion_, x_); }

  void backtrack() {
    const double step = line_search_.backtrack(at_);
    if (monitor_.shows(Verbosity::verbose))
      monitor_.log << "      line search: "
                   << (at_.usable() ? "|r| = " + scientific(at_.norm)
                                    : std::string("inverted or not a number"))
                   << ", step length " << step << "\n";
    x_ = x_start_ + du_fixed_ + step * du_free_;
  }

  /// After an iterate's evaluation: divergence, the release of held state, convergence, the
  /// iteration limit. A record ends the solve; released_ asks for the evaluation again.
  std::optional<StepRecord> test_convergence() {
    const double norm = at_.norm, floor = at_.floor(settings_.force_tolerance);
    // Divergence first: a huge residual is never "converged" by another criterion.
    if (norm > settings_.divergence_factor * std::max(r0_, floor))
      return fail("Newton diverges at iteration " + std::to_string(iteration_) +
                  ": |r| = " + scientific(norm) + ", |r0| = " + scientific(r0_));
    // Near convergence the problem lets go of what it held (release_held()): evaluated again at
    // the same state, it follows its own rules there.
    if ((norm <= settings_.release_tolerance * r0_ || norm <= floor) && problem_.release_held()) {
      released_ = true;
      return std::nullopt;
    }
    if (norm <= settings_.residual_tolerance * r0_ || norm <= floor)
      return converge();
    if (iteration_ == settings_.max_iterations)
      return fail("no convergence in " + std::to_string(settings_.max_iterations) +
                  " iterations, |r| = " + scientific(norm) + " (tolerance " +
                  scientific(std::max(settings_.residual_tolerance * r0_, floor)) + ")");
    return std::nullopt;
  }

  /// The Newton update from the iterate just evaluated (the predictor at iteration 0).
  std::optional<StepRecord> update() {
    const bool first = iteration_ == 0;
    SparseMatrix& K = problem_.tangent();
    const Eigen::VectorXd rhs =
        first ? predictor_rhs(K, r_, increment_, motion_) : Eigen::VectorXd(-r_);
    eliminate_dofs(K, motion_.flags);
    LinearSolver& solver = problem_.linear_solver();
    try {
      solver.factorize(K);
    } catch (const Error& e) {
      return fail(std::string(e.what()) + (first ? rigid_mode_hint : ""), first);
    }
    if (first && solver.negative_pivots() >= 0)
      record_.unstable_directions = solver.negative_pivots() - (n_total_ - n_);
    du_free_ = solver.solve(rhs);
    ++problem_.linear_solves;
    du_fixed_ = Eigen::VectorXd::Zero(n_total_);
    for (int d = 0; d < n_; ++d)
      if (motion_.flags[d]) {
        du_free_[d] = 0.0;
        du_fixed_[d] = first ? increment_[d] : 0.0;
      }
    const double largest = du_free_.allFinite() ? du_free_.head(n_).lpNorm<Eigen::Infinity>() : 0.0;
    if (!du_free_.allFinite() || largest > settings_.singular_factor * problem_.size())
      return fail("the tangent is singular: the update is " +
                      (du_free_.allFinite() ? scientific(largest) : std::string("not a number")) +
                      " for a model of size " + scientific(problem_.size()) +
                      (first ? rigid_mode_hint : ""),
                  first);
    const double energy = std::abs(du_free_.dot(rhs));
    if (first) {
      r0_ = problem_.residual_norm(rhs);
      e0_ = energy;
      line_search_.set_first_residual(r0_);
      print(r0_);
      if (record_.unstable_directions > 0 && monitor_.shows(Verbosity::verbose))
        monitor_.log << "      the tangent has " << record_.unstable_directions
                     << " negative eigenvalue(s) beyond the multipliers: an unstable state\n";
    } else if (energy <= settings_.energy_tolerance * e0_ && at_.norm <= r0_) {
      // (a huge tangent makes |du . r| small whatever r: never accept a residual above the first)
      if (problem_.release_held()) {
        released_ = true;
        return std::nullopt;
      }
      return converge();
    }
    problem_.accept(); // (the iterate that the next update starts from)
    // (the first entry: the predictor's right-hand side, which the convergence tests refer to)
    record_.iterations.push_back({first ? r0_ : at_.norm, energy, line_search_.step()});
    x_start_ = x_;
    line_search_.begin_update(first ? r0_ : at_.norm, at_.state);
    x_ = x_start_ + du_fixed_ + du_free_;
    ++iteration_;
    return std::nullopt;
  }

  StepRecord converge() {
    record_.iterations.push_back(
        {at_.norm, 0.0, record_.iterations.empty() ? 1.0 : record_.iterations.back().step_length});
    problem_.accept();
    advance_path(problem_, path_, path_.x, path_.t, x_, t_, motion_.flags);
    record_.converged = true;
    record_.seconds = seconds_since(start_);
    return record_;
  }

  StepRecord fail(const std::string& why, bool fatal = false) {
    problem_.roll_back();
    record_.failure = why;
    record_.fatal = fatal;
    record_.converged = false;
    record_.seconds = seconds_since(start_);
    return record_;
  }

  /// The iteration's line: |r|, the step length, the problem's status and what changed in its
  /// discrete state, and where the time went (the phase timers since the last line).
  void print(double shown) {
    if (!monitor_.shows(Verbosity::normal))
      return;
    std::ostream& log = monitor_.log;
    log << "    iteration " << std::setw(2) << iteration_ << "  |r| = " << std::scientific
        << std::setprecision(3) << shown;
    if (iteration_)
      log << "  |r|/|r0| = " << (r0_ > 0 ? shown / r0_ : 0.0);
    else
      log << " (the predictor's right-hand side)";
    if (line_search_.step() < 1.0)
      log << "  step length " << std::defaultfloat << line_search_.step() << std::scientific;
    log << (at_.status.empty() ? "" : "  " + at_.status);
    const DiscreteState& from = line_search_.state_start();
    if (iteration_ > 0 && at_.state.flags.size() == from.flags.size() &&
        at_.state.branches.size() == from.branches.size()) {
      int on = 0, off = 0, moved = 0;
      for (std::size_t i = 0; i < at_.state.flags.size(); ++i) {
        on += at_.state.flags[i] && !from.flags[i];
        off += !at_.state.flags[i] && from.flags[i];
      }
      for (std::size_t i = 0; i < at_.state.branches.size(); ++i)
        moved += at_.state.branches[i] != from.branches[i];
      if (on || off)
        log << " (+" << on << " -" << off << ")";
      if (moved)
        log << " (" << moved << " to other master pieces)";
    }
    const PhaseTimes spent = phase_times() - times_before_;
    log << std::fixed << std::setprecision(3) << "  [" << seconds_since(clock_before_)
        << " s: assembly "
        << spent.wall_of(Phase::bulk_assembly) + spent.wall_of(Phase::contact_assembly) +
               spent.wall_of(Phase::contact_search) + spent.wall_of(Phase::projection)
        << ", factorization "
        << spent.wall_of(Phase::symbolic_factorization) +
               spent.wall_of(Phase::numeric_factorization)
        << ", solve " << spent.wall_of(Phase::solve) << "]\n"
        << std::defaultfloat;
    times_before_ = phase_times();
    clock_before_ = Clock::now();
  }

  static constexpr const char* rigid_mode_hint =
      " at the start of the step: a rigid body mode that nothing restrains (a body held only by "
      "contact needs the pair's initial_gap)";

  const NewtonSettings& settings_;
  NonlinearProblem& problem_;
  PathState& path_;
  const IterationMonitor& monitor_;
  const double t_;
  const PrescribedMotion motion_;
  const int n_, n_total_;
  const Clock::time_point start_ = Clock::now();
  StepRecord record_;
  LineSearch line_search_;
  ResidualEvaluation at_;
  Eigen::VectorXd x_, r_, increment_;
  // The last update: x = x_start + du_fixed + s du_free.
  Eigen::VectorXd x_start_, du_free_, du_fixed_;
  double r0_ = 0.0, e0_ = 0.0;
  int iteration_ = 0;
  bool extrapolated_ = false;
  // The problem let go of what it held at x: its evaluation again is where the next update
  // starts, not a trial of the last one (no line search on it).
  bool released_ = false;
  PhaseTimes times_before_ = phase_times();
  Clock::time_point clock_before_ = Clock::now();
};

} // namespace

StepRecord NewtonSolver::solve(NonlinearProblem& problem, PathState& path, double t,
                               const IterationMonitor& monitor) const {
  return NewtonSolve(settings_, problem, path, t, monitor).run();
}

} // namespace mortise
