#include "analysis/relaxation.hpp"

#include "analysis/newton_solver.hpp"

#include "core/error.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <optional>

namespace mortise {

namespace {

using Clock = std::chrono::steady_clock;

/// The state of one relaxation, its steps as methods (Relaxation::relax runs them).
class Relax {
public:
  Relax(const NewtonSettings& settings, NonlinearProblem& problem, PathState& path, double t,
        const IterationMonitor& monitor)
      : settings_(settings), problem_(problem), path_(path), monitor_(monitor), t_(t),
        motion_(problem.prescribed(t)), n_(problem.n_primary()), n_total_(problem.n_unknowns()),
        mu_(settings.relaxation_damping), mu_accepted_(mu_) {
    record_.time = t;
    // The first update carries the prescribed increment, as Newton's predictor.
    increment_ = prescribed_increment(motion_, path.x);
    x_ = x_start_ = path.x;
    r_.resize(n_total_);
  }

  StepRecord run() {
    restart(); // (the converged state's history, not the failed attempts')
    while (iteration_ <= settings_.max_relaxation_iterations) {
      if (monitor_.stop()) {
        record_.interrupted = true;
        return fail("interrupted");
      }
      at_ = problem_.evaluate(x_, t_, motion_, r_);
      if ((iteration_ == 0 || retry_) && !at_.usable())
        return fail("the converged state does not evaluate");
      if (const std::optional<StepRecord> end = judge())
        return *end;
      if (rejected_ || released_) {
        rejected_ = false;
        continue;
      }
      if (const std::optional<StepRecord> end = update())
        return *end;
    }
    return fail("the relaxation did not converge in " +
                std::to_string(settings_.max_relaxation_iterations) + " damped updates");
  }

private:
  void restart() {
    problem_.restore_history(path_.history);
    problem_.begin_increment();
  }

  StepRecord fail(const std::string& why) {
    problem_.restore_history(path_.history);
    record_.failure = why;
    record_.converged = false;
    record_.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    return record_;
  }

  /// The iterate just evaluated: its update rejected (rejected_: from its start again with 4
  /// times the damping), or accepted, then the release of held state (released_), convergence
  /// and the update limit.
  std::optional<StepRecord> judge() {
    const bool usable = at_.usable();
    // Unless |r| grew as much after an update 4 times shorter: a jump of the residual (a slave
    // point handed to another master piece), which no damping makes smaller; the update
    // crosses it, with the damping of the last accepted one.
    const bool jump = usable && rejected_norm_ > 0 && at_.norm >= 0.9 * rejected_norm_;
    // The energy's change along the update, by the trapezoidal rule on the primary residual
    // (its gradient): the update is a descent at its start, and must end lower.
    const double energy_change =
        usable && iteration_ > 1
            ? 0.5 * (r_start_.head(n_).dot(du_last_.head(n_)) + r_.head(n_).dot(du_last_.head(n_)))
            : 0.0;
    if (iteration_ > 0 && !released_ && !retry_ &&
        (!usable || at_.norm > 4 * norm_start_ || energy_change > 0) && !jump)
      return reject(usable);
    if (iteration_ > 0 && !released_ && !retry_) {
      if (jump)
        mu_ = mu_accepted_;
      else
        mu_ *= std::min(0.7, at_.norm / norm_start_); // (switched evolution relaxation)
      mu_accepted_ = mu_;
      rejections_ = 0;
      rejected_norm_ = 0.0;
    }
    const bool after_release = released_; // (the same state again: no update of its own)
    released_ = false;
    if (iteration_ == 0 || retry_)
      return std::nullopt;
    const double norm = at_.norm, floor = at_.floor(settings_.force_tolerance);
    if (monitor_.shows(Verbosity::normal))
      monitor_.log << "    relaxation " << std::setw(3) << iteration_
                   << "  |r| = " << scientific(norm)
                   << "  |r|/|r0| = " << scientific(r0_ > 0 ? norm / r0_ : 0.0)
                   << "  mu = " << scientific(mu_) << (at_.status.empty() ? "" : "  " + at_.status)
                   << "\n";
    if (after_release)
      record_.iterations.back() = {norm, 0.0, 1.0};
    else
      record_.iterations.push_back({norm, 0.0, 1.0});
    if ((norm <= settings_.release_tolerance * r0_ || norm <= floor) && problem_.release_held()) {
      released_ = true;
      return std::nullopt;
    }
    if (norm <= settings_.residual_tolerance * r0_ || norm <= floor) {
      if (saddle_ || record_.unstable_directions > 0)
        return fail("the relaxation converged to an unstable state (its tangent has negative "
                    "eigenvalues beyond the multipliers)");
      problem_.accept();
      advance_path(problem_, path_, path_.x, -1.0, x_, t_, motion_.flags);
      record_.converged = true;
      record_.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
      return record_;
    }
    if (iteration_ == settings_.max_relaxation_iterations)
      return fail("the relaxation did not converge in " +
                  std::to_string(settings_.max_relaxation_iterations) + " damped updates");
    return std::nullopt;
  }

  std::optional<StepRecord> reject(bool usable) {
    if (++rejections_ > 20)
      return fail("the damped updates are rejected 20 times in a row (mu = " + scientific(mu_) +
                  ")");
    rejected_norm_ = usable ? at_.norm : 0.0;
    mu_ *= 4;
    if (monitor_.shows(Verbosity::verbose))
      monitor_.log << "      relaxation: update rejected ("
                   << (usable ? "|r| = " + scientific(at_.norm)
                              : std::string("inverted or not a number"))
                   << "), mu = " << scientific(mu_) << "\n";
    x_ = x_start_;
    retry_ = true;
    rejected_ = true;
    if (--iteration_ == 0) // (the relaxation's start again)
      restart();
    return std::nullopt;
  }

  /// The damped tangent K + mu diag(D, -S): its pattern holds every diagonal entry. The
  /// constraint unknowns (multipliers of constraints B^T u) are damped by the Schur scale
  /// S_i = sum_j B_ji^2 / D_j of the damping they see: a proximal term, without which the
  /// constraints' residual, met through the damped primary unknowns alone, would need multiplier
  /// updates growing with mu.
  void damp(SparseMatrix& K, double amount) const {
    for (int d = 0; d < n_total_; ++d)
      if (damping_[d] > 0 || schur_[d] > 0)
        K.coeffRef(d, d) += amount * (damping_[d] - schur_[d]);
  }

  /// The damped update from the iterate just evaluated (the first carries the prescribed
  /// increment); mu grows until K + mu D has no negative eigenvalue beyond the constraint
  /// unknowns (where the linear solver counts them), so that the updates leave an unstable
  /// equilibrium (a saddle of the energy) instead of converging to it.
  std::optional<StepRecord> update() {
    problem_.accept(); // (the iterate that the next update starts from)
    SparseMatrix& K = problem_.tangent();
    const Eigen::VectorXd rhs =
        iteration_ == 0 ? predictor_rhs(K, r_, increment_, motion_) : Eigen::VectorXd(-r_);
    if (iteration_ == 0) {
      damping_ = Eigen::VectorXd::Zero(n_total_); // D: the primary block's diagonal
      for (int d = 0; d < n_; ++d)
        if (!motion_.flags[d])
          damping_[d] = std::abs(K.coeff(d, d));
    }
    schur_ = Eigen::VectorXd::Zero(n_total_);
    for (int c = n_; c < n_total_; ++c)
      for (SparseMatrix::InnerIterator it(K, c); it; ++it)
        if (it.row() < n_ && damping_[it.row()] > 0)
          schur_[c] += it.value() * it.value() / damping_[it.row()];
    double mu_now = mu_ < 1e-12 ? 0.0 : mu_;
    damp(K, mu_now);
    eliminate_dofs(K, motion_.flags);
    saddle_ = false;
    LinearSolver& solver = problem_.linear_solver();
    for (int attempt = 0;; ++attempt) {
      try {
        solver.factorize(K);
      } catch (const Error& e) {
        return fail(e.what());
      }
      const int unstable =
          solver.negative_pivots() >= 0 ? solver.negative_pivots() - (n_total_ - n_) : 0;
      record_.unstable_directions = unstable;
      if (unstable <= 0 || attempt == 30)
        break;
      const double more = std::max(4 * mu_now, 1e-3 * settings_.relaxation_damping);
      damp(K, more - mu_now);
      mu_now = more;
      mu_ = more;
      saddle_ = true;
    }
    Eigen::VectorXd du = solver.solve(rhs);
    ++problem_.linear_solves;
    for (int d = 0; d < n_; ++d)
      if (motion_.flags[d])
        du[d] = iteration_ == 0 ? increment_[d] : 0.0;
    if (!du.allFinite())
      return fail("the damped tangent is singular");
    if (iteration_ == 0 && !retry_) {
      r0_ = problem_.residual_norm(rhs);
      record_.iterations.push_back({r0_, 0.0, 1.0});
      if (monitor_.shows(Verbosity::normal))
        monitor_.log << "    relaxation   0  |r| = " << scientific(r0_)
                     << " (the predictor's right-hand side)  mu = " << scientific(mu_) << "\n";
      norm_start_ = r0_;
    } else if (iteration_ > 0) {
      norm_start_ = at_.norm;
    }
    retry_ = false;
    x_start_ = x_;
    r_start_ = r_;
    du_last_ = du;
    x_ = x_start_ + du;
    ++iteration_;
    return std::nullopt;
  }

  const NewtonSettings& settings_;
  NonlinearProblem& problem_;
  PathState& path_;
  const IterationMonitor& monitor_;
  const double t_;
  const PrescribedMotion motion_;
  const int n_, n_total_;
  const Clock::time_point start_ = Clock::now();
  StepRecord record_;
  ResidualEvaluation at_;
  Eigen::VectorXd increment_, x_, x_start_, r_, damping_, schur_;
  Eigen::VectorXd r_start_, du_last_; ///< the residual where the last update started, the update
  double mu_, mu_accepted_;           ///< the damping, and the last accepted one
  double rejected_norm_ = 0.0, r0_ = 0.0, norm_start_ = 0.0;
  bool released_ = false;
  bool rejected_ = false; ///< the last update was rejected: evaluate at its start again
  bool retry_ = false;    ///< at an update's start again, after its update was rejected
  bool saddle_ = false;   ///< the last update's K + mu D needed a larger mu to be stable
  int iteration_ = 0, rejections_ = 0;
};

} // namespace

StepRecord Relaxation::relax(NonlinearProblem& problem, PathState& path, double t,
                             const IterationMonitor& monitor) const {
  return Relax(settings_, problem, path, t, monitor).run();
}

} // namespace mortise
