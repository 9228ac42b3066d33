#include "analysis/static_solver.hpp"

#include "analysis/phase_times.hpp"
#include "analysis/rigid_modes.hpp"

#include "geometry/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <set>
#include <sstream>
#include <variant>

namespace mortise {

StaticSolver::StaticSolver(const std::vector<Body>& bodies, LoadCase loads, NewtonSettings settings,
                           LinearSolverKind solver)
    : bodies_(bodies), loads_(std::move(loads)), settings_(settings), assembler_(bodies),
      solver_kind_(has_follower_loads(loads_) ? LinearSolverKind::lu : solver),
      solver_(make_linear_solver(solver_kind_)) {
  check_conditions(bodies_, loads_);
  u_.setZero(assembler_.dofs().n_dofs);
  reactions_.setZero(assembler_.dofs().n_dofs);
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (const Body& body : bodies_) {
    const Eigen::MatrixXd& X = body.mesh.reference_nodes;
    if (X.rows() == 0)
      continue;
    low = low.cwiseMin(X.colwise().minCoeff().transpose());
    high = high.cwiseMax(X.colwise().maxCoeff().transpose());
  }
  model_size_ = bodies_.empty() ? 1.0 : (high - low).norm();
}

void StaticSolver::add_contribution(SystemContribution& contribution) {
  MORTISE_CHECK(time_ == 0.0 && n_solves_ == 0, "contributions are added before the first solve");
  offsets_.push_back(static_cast<int>(u_.size()));
  contributions_.push_back(&contribution);
  converged_history_.push_back(contribution.committed_history());
  u_.conservativeResize(u_.size() + contribution.n_unknowns());
  u_.tail(contribution.n_unknowns()).setZero();
  reactions_.setZero(u_.size());
  // The saddle point is symmetric (the bulk and the contact tangent (62)-(71) are) unless
  // follower loads or the scene ask for LU.
  if (solver_kind_ != LinearSolverKind::lu)
    solver_kind_ = LinearSolverKind::symmetric_indefinite;
  solver_ = make_linear_solver(solver_kind_);
}

namespace {

std::string scientific(double value) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(3) << value;
  return out.str();
}

/// Copies `next` into the pattern of `K` (zeros where `next` has no entry) if that pattern holds
/// all of `next`'s entries; returns false (K unchanged) otherwise.
bool scatter_into_pattern(const SparseMatrix& next, SparseMatrix& K) {
  if (next.rows() != K.rows() || next.cols() != K.cols())
    return false;
  for (int c = 0; c < next.outerSize(); ++c) { // first check, so that K is unchanged on false
    int k = K.outerIndexPtr()[c];
    const int k_end = K.outerIndexPtr()[c + 1];
    for (int i = next.outerIndexPtr()[c]; i < next.outerIndexPtr()[c + 1]; ++i) {
      while (k < k_end && K.innerIndexPtr()[k] < next.innerIndexPtr()[i])
        ++k;
      if (k == k_end || K.innerIndexPtr()[k] != next.innerIndexPtr()[i])
        return false;
    }
  }
  for (int c = 0; c < next.outerSize(); ++c) {
    int k = K.outerIndexPtr()[c];
    for (int i = next.outerIndexPtr()[c]; i < next.outerIndexPtr()[c + 1]; ++i) {
      for (; K.innerIndexPtr()[k] < next.innerIndexPtr()[i]; ++k)
        K.valuePtr()[k] = 0.0;
      K.valuePtr()[k++] = next.valuePtr()[i];
    }
    for (; k < K.outerIndexPtr()[c + 1]; ++k)
      K.valuePtr()[k] = 0.0;
  }
  return true;
}

/// The bulk tangent (n x n) embedded in the system of all unknowns, plus the contributions'
/// entries, into K. The pattern of K is kept while it holds the new entries (an active set that
/// shrinks or returns), so that the factorization's symbolic analysis is reused; where it does
/// not, K takes the union of the old and new patterns, or only the new one once the union has a
/// quarter more entries than needed. Returns true if the pattern of K changed.
bool combine_tangent(const SparseMatrix& bulk, std::vector<Eigen::Triplet<double>>& entries,
                     int n_total, SparseMatrix& K) {
  for (int d = bulk.rows(); d < n_total; ++d) // a structural diagonal for every own unknown
    entries.emplace_back(d, d, 0.0);
  SparseMatrix contributions(n_total, n_total);
  contributions.setFromTriplets(entries.begin(), entries.end());
  SparseMatrix embedded = bulk;
  embedded.conservativeResize(n_total, n_total);
  SparseMatrix next = embedded + contributions; // (a merge of the sorted columns)
  next.makeCompressed();
  if (scatter_into_pattern(next, K))
    return false;
  if (K.rows() == n_total && K.cols() == n_total) {
    SparseMatrix merged = next + 0.0 * K; // (the union of the patterns, with next's values)
    merged.makeCompressed();
    if (merged.nonZeros() <= next.nonZeros() + next.nonZeros() / 4) {
      K = std::move(merged);
      return true;
    }
  }
  K = std::move(next);
  return true;
}

bool all_linear_elastic(const std::vector<Body>& bodies) {
  auto linear = [](const Material& m) { return std::holds_alternative<LinearElastic>(m); };
  for (const Body& body : bodies) {
    if (!linear(body.material))
      return false;
    for (const auto& [region, material] : body.region_materials)
      if (!linear(material))
        return false;
  }
  return true;
}

} // namespace

void StaticSolver::converge_to(const Eigen::VectorXd& before, double time_before,
                               const Eigen::VectorXd& u, double t, const Eigen::VectorXd& reactions,
                               const std::vector<char>& constrained) {
  u_before_ = before; // (first: `before` may be u_)
  time_before_ = time_before;
  u_ = u;
  time_ = t;
  reactions_ = reactions;
  constrained_ = constrained;
  converged_history_.clear();
  for (SystemContribution* c : contributions_) {
    c->commit();
    converged_history_.push_back(c->committed_history());
  }
}

void StaticSolver::restore_converged_history() {
  for (std::size_t k = 0; k < contributions_.size(); ++k)
    contributions_[k]->restore_history(converged_history_[k]);
}

bool StaticSolver::contributions_settled() {
  bool all = true;
  for (SystemContribution* c : contributions_)
    all = !c->release_held() && all; // (every one lets go of what it held)
  return all;
}

void StaticSolver::transact(void (SystemContribution::*transaction)()) {
  for (SystemContribution* c : contributions_)
    (c->*transaction)();
}

StaticSolver::Residual StaticSolver::complete_residual(
    const Eigen::VectorXd& u, const Eigen::VectorXd& R_bulk, double time,
    const std::vector<char>& constrained, const Eigen::VectorXd& f_ext, Eigen::VectorXd& r,
    Eigen::VectorXd& out_of_balance, std::vector<Eigen::Triplet<double>>& entries) {
  const int n = assembler_.dofs().n_dofs;
  Residual result;
  Eigen::VectorXd R = Eigen::VectorXd::Zero(u.size());
  R.head(n) = R_bulk;
  entries.clear();
  for (std::size_t k = 0; k < contributions_.size(); ++k) {
    contributions_[k]->evaluate(u, offsets_[k], time, R, &entries);
    result.status += (result.status.empty() ? "" : ", ") + contributions_[k]->status();
    result.state.append(contributions_[k]->discrete_state());
  }
  Eigen::VectorXd f = f_ext;
  if (has_follower_loads(loads_)) {
    Eigen::VectorXd f_u = f.head(n);
    add_follower_loads(bodies_, assembler_.dofs(), loads_, time, u.head(n), f_u, &assembler_);
    f.head(n) = f_u;
  }
  r = R - f;
  out_of_balance = r;
  for (int d = 0; d < n; ++d)
    if (constrained[d])
      r[d] = 0.0;
  // (stableNorm's blockwise scaling can miss a NaN: 0 for (0, ..., 0, NaN))
  result.norm = r.allFinite() ? r.stableNorm() : std::numeric_limits<double>::quiet_NaN();
  result.scale = std::max(f.head(n).stableNorm(), R_bulk.stableNorm());
  return result;
}

void StaticSolver::motion_at(double t, std::vector<char>& constrained, Eigen::VectorXd& prescribed,
                             Eigen::VectorXd& f_ext) const {
  const int n = assembler_.dofs().n_dofs;
  prescribed_dofs(bodies_, assembler_.dofs(), loads_, t, constrained, prescribed);
  constrained.resize(u_.size(), 0);
  f_ext = Eigen::VectorXd::Zero(u_.size());
  f_ext.head(n) = external_forces(bodies_, assembler_.dofs(), loads_, t);
}

SparseMatrix& StaticSolver::system_tangent(std::vector<Eigen::Triplet<double>>& entries) {
  if (contributions_.empty())
    return assembler_.tangent();
  const PhaseTimer timer(Phase::contact_assembly); // (the contributions' share of K)
  if (combine_tangent(assembler_.tangent(), entries, static_cast<int>(u_.size()), full_tangent_))
    solver_->reset();
  return full_tangent_;
}

StepRecord StaticSolver::solve_to(double t, Verbosity verbosity, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  StepRecord record;
  record.time = t;
  const int n = assembler_.dofs().n_dofs;
  const int n_total = static_cast<int>(u_.size());
  std::vector<char> constrained;
  Eigen::VectorXd prescribed, f_ext;
  motion_at(t, constrained, prescribed, f_ext);
  // The start: u_n, or with the extrapolating predictor u_n + (t - t_n) / (t_n - t_n-1)
  // (u_n - u_n-1).
  Eigen::VectorXd u = u_;
  bool extrapolated = false;
  if (settings_.extrapolate && time_before_ >= 0 && time_ > time_before_ &&
      u_before_.size() == u_.size()) {
    // Only while the prescribed motion goes on as before: its extrapolation within 10% of its
    // increment (not where an indentation turns into sliding).
    const Eigen::VectorXd trial = u_ + (t - time_) / (time_ - time_before_) * (u_ - u_before_);
    double miss = 0.0, step = 0.0;
    for (int d = 0; d < n; ++d)
      if (constrained[d]) {
        miss += std::pow(prescribed[d] - trial[d], 2);
        step += std::pow(prescribed[d] - u_[d], 2);
      }
    if (miss <= 0.01 * step) {
      u = trial;
      extrapolated = true;
    }
  }
  // The prescribed increment from the start: a load for the free dofs through the tangent in the
  // first solve (the predictor), so that the free dofs next to a moved face follow it.
  Eigen::VectorXd increment = Eigen::VectorXd::Zero(n_total);
  auto prescribed_increment = [&] {
    for (int d = 0; d < n; ++d)
      if (constrained[d])
        increment[d] = prescribed[d] - u[d];
  };
  prescribed_increment();
  const bool follower = has_follower_loads(loads_);
  Eigen::VectorXd R_bulk, r(n_total), out_of_balance;
  std::vector<Eigen::Triplet<double>> entries;
  transact(&SystemContribution::begin_increment);
  auto fail = [&](const std::string& why, bool fatal = false) {
    transact(&SystemContribution::roll_back);
    record.failure = why;
    record.fatal = fatal;
    record.converged = false;
    record.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return record;
  };
  auto accept = [&](const Eigen::VectorXd& u, double norm) {
    record.iterations.push_back(
        {norm, 0.0, record.iterations.empty() ? 1.0 : record.iterations.back().step_length});
    transact(&SystemContribution::accept);
    converge_to(u_, time_, u, t, out_of_balance, constrained);
    record.converged = true;
    record.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return record;
  };

  Eigen::VectorXd u_start, du_free, du_fixed; // the last update: u = u_start + du_fixed + s du_free
  double norm_start = 0.0, step_length = 1.0, r0 = 0.0, e0 = 0.0;
  DiscreteState state_start;
  std::set<DiscreteState> seen_states; // the discrete states of the iterates so far
  int backtracks = 0;
  // The contributions let go of what they held at u: its evaluation again is where the next
  // update starts, not a trial of the last one (no line search on it).
  bool released = false;
  // A linear scene (small-strain materials, dead loads, no contributions) has R_int(u) = K u with
  // the constant K of the first assembly: the residuals after it are one product, no assembly.
  const bool linear = contributions_.empty() && !follower && all_linear_elastic(bodies_);
  SparseMatrix K_linear;
  PhaseTimes times_before = phase_times();
  auto clock_before = std::chrono::steady_clock::now();
  for (int iteration = 0; iteration <= settings_.max_iterations;) {
    if (stop_requested_ && stop_requested_()) {
      record.interrupted = true;
      return fail("interrupted", true);
    }
    // The residual (and tangent) at u.
    SystemAssembler::Result assembled;
    if (linear && iteration > 0) {
      R_bulk = K_linear * u.head(n);
    } else {
      assembled = assembler_.assemble(u.head(n), R_bulk, true);
      if (linear)
        K_linear = assembler_.tangent(); // (before the elimination of the prescribed dofs)
    }
    double norm = std::numeric_limits<double>::quiet_NaN(), scale = 0.0;
    std::string status;
    DiscreteState discrete_state;
    if (assembled.valid) {
      const Residual at =
          complete_residual(u, R_bulk, t, constrained, f_ext, r, out_of_balance, entries);
      norm = at.norm;
      scale = at.scale;
      status = at.status;
      discrete_state = at.state;
    }
    const bool usable = assembled.valid && std::isfinite(norm);
    if (iteration == 0 && extrapolated && !usable) { // start again from u_n
      u = u_;
      extrapolated = false;
      prescribed_increment();
      continue;
    }

    // Line search: shorten a free update that inverts an element, or that does not decrease |r|
    // enough (Armijo: |r_s|^2 <= (1 - 2 c s) |r_0|^2) on the branch (discrete state) it started
    // from. The next trial minimises the quadratic through |r_0|^2, its slope -2 |r_0|^2 (a
    // Newton direction) and |r_s|^2, kept within [0.1 s, 0.5 s] (Dennis and Schnabel, A6.3.1);
    // a trial whose branches (master pieces) changed halves the step instead: its residual has
    // jumped and says nothing about the curvature of the branch the update started on.
    const bool sufficient =
        usable && norm * norm <= (1 - 2 * settings_.sufficient_decrease * step_length) *
                                     norm_start * norm_start;
    // An update that changes the discrete state is let through, unless that state was seen
    // before in this solve (cycling) or |r| grows past branch_growth times the larger of |r| at
    // the update's start and |r_0|: then it must decrease |r| like any other.
    const bool new_branch = discrete_state != state_start &&
                            (!settings_.end_cycling || seen_states.count(discrete_state) == 0) &&
                            usable && norm <= settings_.branch_growth * std::max(norm_start, r0);
    if (iteration > 0 && !released && backtracks < settings_.max_line_search &&
        (!usable || (!sufficient && !new_branch))) {
      ++backtracks;
      double next = step_length / 2;
      if (usable &&
          !(settings_.halve_across_branches && discrete_state.branches != state_start.branches)) {
        const double n0 = norm_start * norm_start, ns = norm * norm, s = step_length;
        next = std::clamp(n0 * s * s / (ns - n0 + 2 * n0 * s), 0.1 * s, 0.5 * s);
      }
      step_length = next;
      if (verbosity == Verbosity::verbose)
        log << "      line search: "
            << (usable ? "|r| = " + scientific(norm) : std::string("inverted or not a number"))
            << ", step length " << step_length << "\n";
      u = u_start + du_fixed + step_length * du_free;
      continue;
    }
    released = false;
    if (!assembled.valid)
      return fail("element " + std::to_string(assembled.element) + " of body \"" +
                  bodies_[assembled.body].name + "\" is inverted (det F <= 0)");
    if (!std::isfinite(norm))
      return fail("the residual is not a number");
    const double force_floor = settings_.force_tolerance * scale;
    auto print = [&](double shown) {
      if (verbosity == Verbosity::quiet)
        return;
      log << "    iteration " << std::setw(2) << iteration << "  |r| = " << std::scientific
          << std::setprecision(3) << shown;
      if (iteration)
        log << "  |r|/|r0| = " << (r0 > 0 ? shown / r0 : 0.0);
      else
        log << " (the predictor's right-hand side)";
      if (step_length < 1.0)
        log << "  step length " << std::defaultfloat << step_length << std::scientific;
      log << (status.empty() ? "" : "  " + status);
      if (iteration > 0 && discrete_state.flags.size() == state_start.flags.size() &&
          discrete_state.branches.size() == state_start.branches.size()) {
        int on = 0, off = 0, moved = 0;
        for (std::size_t i = 0; i < discrete_state.flags.size(); ++i) {
          on += discrete_state.flags[i] && !state_start.flags[i];
          off += !discrete_state.flags[i] && state_start.flags[i];
        }
        for (std::size_t i = 0; i < discrete_state.branches.size(); ++i)
          moved += discrete_state.branches[i] != state_start.branches[i];
        if (on || off)
          log << " (+" << on << " -" << off << ")";
        if (moved)
          log << " (" << moved << " to other master pieces)";
      }
      // the iteration's time, and where it went (the phase timers since the last line)
      const PhaseTimes spent = phase_times() - times_before;
      const auto now = std::chrono::steady_clock::now();
      log << std::fixed << std::setprecision(3) << "  ["
          << std::chrono::duration<double>(now - clock_before).count() << " s: assembly "
          << spent.wall_of(Phase::bulk_assembly) + spent.wall_of(Phase::contact_assembly) +
                 spent.wall_of(Phase::contact_search) + spent.wall_of(Phase::projection)
          << ", factorization "
          << spent.wall_of(Phase::symbolic_factorization) +
                 spent.wall_of(Phase::numeric_factorization)
          << ", solve " << spent.wall_of(Phase::solve) << "]\n"
          << std::defaultfloat;
      times_before = phase_times();
      clock_before = now;
    };
    if (iteration > 0)
      print(norm);
    if (iteration > 0) {
      // Divergence first: a huge residual is never "converged" by another criterion.
      if (norm > settings_.divergence_factor * std::max(r0, force_floor))
        return fail("Newton diverges at iteration " + std::to_string(iteration) +
                    ": |r| = " + scientific(norm) + ", |r0| = " + scientific(r0));
      // Near convergence the contributions let go of what they held (release_held()): evaluated
      // again at the same state, they follow their own rules there.
      if ((norm <= settings_.release_tolerance * r0 || norm <= force_floor) &&
          !contributions_settled()) {
        released = true;
        continue;
      }
      if (norm <= settings_.residual_tolerance * r0 || norm <= force_floor)
        return accept(u, norm);
      if (iteration == settings_.max_iterations)
        return fail("no convergence in " + std::to_string(settings_.max_iterations) +
                    " iterations, |r| = " + scientific(norm) + " (tolerance " +
                    scientific(std::max(settings_.residual_tolerance * r0, force_floor)) + ")");
    }

    SparseMatrix* K = &system_tangent(entries);
    Eigen::VectorXd rhs = -r;
    if (iteration == 0) {
      // Predictor: K_ff du_f = -r_f - K_fp du_p with du_p the prescribed increment.
      rhs -= *K * increment;
      for (int d = 0; d < n; ++d)
        if (constrained[d])
          rhs[d] = 0.0;
    }
    eliminate_dofs(*K, constrained);
    const bool first = iteration == 0;
    try {
      solver_->factorize(*K);
    } catch (const Error& e) {
      return fail(std::string(e.what()) +
                      (first ? " at the start of the step: a rigid body mode that nothing "
                               "restrains (a body held only by contact needs the pair's "
                               "initial_gap)"
                             : ""),
                  first);
    }
    if (first && solver_->negative_pivots() >= 0)
      record.unstable_directions = solver_->negative_pivots() - (n_total - n);
    du_free = solver_->solve(rhs);
    ++n_solves_;
    du_fixed = Eigen::VectorXd::Zero(n_total);
    for (int d = 0; d < n; ++d)
      if (constrained[d]) {
        du_free[d] = 0.0;
        du_fixed[d] = first ? increment[d] : 0.0;
      }
    if (!du_free.allFinite() ||
        du_free.head(n).lpNorm<Eigen::Infinity>() > settings_.singular_factor * model_size_)
      return fail("the tangent is singular: the update is " +
                      (du_free.allFinite() ? scientific(du_free.head(n).lpNorm<Eigen::Infinity>())
                                           : std::string("not a number")) +
                      " for a model of size " + scientific(model_size_) +
                      (first ? " (a rigid body mode that nothing restrains; a body held only "
                               "by contact needs the pair's initial_gap)"
                             : ""),
                  first);
    const double energy = std::abs(du_free.dot(rhs));
    if (first) {
      r0 = rhs.stableNorm();
      e0 = energy;
      print(r0);
      if (record.unstable_directions > 0 && verbosity == Verbosity::verbose)
        log << "      the tangent has " << record.unstable_directions
            << " negative eigenvalue(s) beyond the multipliers: an unstable state\n";
    } else if (energy <= settings_.energy_tolerance * e0 && norm <= r0) {
      // (a huge tangent makes |du . r| small whatever r: never accept a residual above the first)
      if (!contributions_settled()) {
        released = true;
        continue;
      }
      return accept(u, norm);
    }
    transact(&SystemContribution::accept); // (the iterate that the next update starts from)
    // (the first entry: the predictor's right-hand side, which the convergence tests refer to)
    record.iterations.push_back({first ? r0 : norm, energy, step_length});
    u_start = u;
    state_start = discrete_state;
    seen_states.insert(discrete_state);
    norm_start = first ? r0 : norm;
    step_length = 1.0;
    backtracks = 0;
    u = u_start + du_fixed + du_free;
    ++iteration;
  }
  return fail("no convergence");
}

StaticSolver::Continuation StaticSolver::continue_along_path(double beyond, double end,
                                                             double nominal, Verbosity verbosity,
                                                             std::ostream& log) {
  Continuation result;
  result.lowest = result.highest = time_;
  const int n = assembler_.dofs().n_dofs;
  const int n_total = static_cast<int>(u_.size());
  if (time_before_ < 0 || u_before_.size() != u_.size()) { // (run() does not ask then)
    result.failure = "no earlier converged state gives the path's direction";
    return result;
  }
  auto length = [n](const Eigen::VectorXd& v) { return v.head(n).stableNorm(); };
  Eigen::VectorXd x_before = u_before_, x = u_;
  double t_before = time_before_, t = time_;
  // The contributions start from the converged state (not the failed attempts'), commit along
  // the path, and return to the converged state where it does not pass.
  restore_converged_history();
  auto give_up = [&](const std::string& why) {
    restore_converged_history();
    result.failure = why;
    return result;
  };
  std::vector<std::any> path_history; // (at the path's last state)
  if (t_before > t) { // (a solve back from a continuation's state: the path goes on towards it)
    x_before = 2 * x - x_before;
    t_before = 2 * t - t_before;
  }
  // The first length: the secant's, scaled to the time of the increment that failed.
  double ds = length(x - x_before) * std::min(1.0, (beyond - t) / (t - t_before));
  const double ds_min = 1e-4 * ds;
  const bool verbose = verbosity == Verbosity::verbose;
  std::vector<char> constrained, constrained_h;
  Eigen::VectorXd prescribed, prescribed_h, R_bulk, r, out_of_balance, f_ext, f_ext_h;
  std::vector<Eigen::Triplet<double>> entries;
  // The prescribed dofs and external loads at t, and their rates (one-sided differences: the
  // time functions are piecewise linear).
  Eigen::VectorXd g_rate(n_total), f_rate(n_total);
  auto motion_and_rates_at = [&](double time) {
    const double h = 1e-7;
    motion_at(time, constrained, prescribed, f_ext);
    motion_at(time + h, constrained_h, prescribed_h, f_ext_h);
    g_rate.setZero();
    for (int d = 0; d < n; ++d)
      if (constrained[d])
        g_rate[d] = (prescribed_h[d] - prescribed[d]) / h;
    f_rate = (f_ext_h - f_ext) / h;
  };
  int increments = 0, overshoots = 0;
  bool unstable_seen = false; // (the path has passed a fold)
  while (increments < settings_.max_arc_increments) {
    if (stop_requested_ && stop_requested_()) {
      result.interrupted = true;
      return give_up("interrupted");
    }
    // Riks' normal plane: d . (x - x_n) = ds, d the last increment's direction (unit in the
    // displacements), the predictor x_n + ds d.
    const double span = length(x - x_before);
    if (!(span > 0))
      return give_up("the last two states are the same: no direction for the path");
    const Eigen::VectorXd d = (x - x_before) / span;
    const double d_t = (t - t_before) / span;
    if (std::abs(d_t) * ds > nominal) // (at most a step's time per increment)
      ds = nominal / std::abs(d_t);
    path_history.clear();
    for (SystemContribution* c : contributions_)
      path_history.push_back(c->committed_history());
    transact(&SystemContribution::begin_increment);
    Eigen::VectorXd y = x + ds * d;
    double s = t + ds * d_t, r0 = 0.0;
    bool converged = false;
    int iteration = 0, negative = -1, backtracks = 0;
    // The last correction: (y, s) = (y_start, s_start) + step (correction, correction_t).
    Eigen::VectorXd correction, y_start;
    double correction_t = 0.0, s_start = 0.0, step = 1.0, norm_start = 0.0;
    DiscreteState state_start;
    std::set<DiscreteState> seen;
    std::string why;
    auto shorten = [&] {
      step /= 2;
      y = y_start + step * correction;
      s = s_start + step * correction_t;
    };
    while (true) {
      motion_and_rates_at(s);
      for (int k = 0; k < n; ++k)
        if (constrained[k])
          y[k] = prescribed[k];
      const SystemAssembler::Result assembled = assembler_.assemble(y.head(n), R_bulk, true);
      if (!assembled.valid) {
        if (iteration == 0 || ++backtracks > settings_.max_line_search) {
          why = "element " + std::to_string(assembled.element) + " of body \"" +
                bodies_[assembled.body].name + "\" is inverted";
          break;
        }
        shorten(); // (no contribution saw this state)
        continue;
      }
      const Residual at =
          complete_residual(y, R_bulk, s, constrained, f_ext, r, out_of_balance, entries);
      if (!std::isfinite(at.norm)) {
        why = "the residual is not a number";
        break;
      }
      // The line search of solve_to(), on the corrections: shortened where |r| does not
      // decrease enough, unless the discrete state is new in this increment (and |r| not above
      // the growth bound).
      if (iteration > 0 && backtracks < settings_.max_line_search) {
        const bool sufficient =
            at.norm * at.norm <=
            (1 - 2 * settings_.sufficient_decrease * step) * norm_start * norm_start;
        const bool new_branch = at.state != state_start && seen.count(at.state) == 0 &&
                                at.norm <= settings_.branch_growth * std::max(norm_start, r0);
        if (!sufficient && !new_branch) {
          ++backtracks;
          shorten(); // (a rejected trial leaves no trace)
          continue;
        }
      }
      const double plane = d.head(n).dot((y - x).head(n)) - ds;
      if (iteration == 0)
        r0 = at.norm;
      if (verbose)
        log << "      path increment " << increments + 1 << ", iteration " << iteration
            << ": t = " << std::setprecision(7) << s << std::setprecision(6)
            << ", |r| = " << scientific(at.norm)
            << (step < 1 ? ", step length " + std::to_string(step) : "") << "  " << at.status
            << "\n";
      if (iteration > 0 && (at.norm <= settings_.residual_tolerance * r0 ||
                            at.norm <= settings_.force_tolerance * at.scale)) {
        if (contributions_settled()) {
          transact(&SystemContribution::accept);
          converged = true;
          break;
        }
        continue; // (evaluated again at the same state: what it held let go)
      }
      if (iteration == settings_.max_iterations) {
        why = "no convergence in " + std::to_string(iteration) +
              " iterations, |r| = " + scientific(at.norm);
        break;
      }
      transact(&SystemContribution::accept);
      SparseMatrix* K = &system_tangent(entries);
      // Bordering: K a = -r, K b = -dr/dt (the prescribed motion's rate through K, the loads'),
      // the increment of t from the linearised plane d . (a + dt b + g' dt) = -plane.
      Eigen::VectorXd rate = *K * g_rate - f_rate;
      for (int k = 0; k < n; ++k)
        if (constrained[k])
          rate[k] = 0.0;
      eliminate_dofs(*K, constrained);
      try {
        solver_->factorize(*K);
      } catch (const Error& e) {
        why = e.what();
        break;
      }
      negative = solver_->negative_pivots();
      if (iteration == 0) // (as solve_to()'s r_0: with the load of the predicted time increment)
        r0 = std::max(r0, rate.stableNorm() * std::abs(s - t));
      const Eigen::VectorXd a = solver_->solve(-r), b = solver_->solve(-rate);
      n_solves_ += 2;
      correction = a;
      Eigen::VectorXd b_free = b;
      for (int k = 0; k < n; ++k)
        if (constrained[k])
          correction[k] = b_free[k] = 0.0;
      const double slope = d.head(n).dot(b_free.head(n) + g_rate.head(n));
      correction_t = -(plane + d.head(n).dot(correction.head(n))) / slope;
      correction += correction_t * b_free;
      if (!correction.allFinite() || !std::isfinite(correction_t)) {
        why = "the bordered system is singular";
        break;
      }
      y_start = y;
      s_start = s;
      norm_start = at.norm;
      state_start = at.state;
      seen.insert(at.state);
      step = 1.0;
      backtracks = 0;
      y += correction;
      s += correction_t;
      ++iteration;
    }
    // Past the step's end: shorter, to stop within the step (the path crosses t in between),
    // up to 8 times; then the caller solves back to the step's end.
    if (converged && s > end && ++overshoots <= 8) {
      converged = false;
      why = "past the step's end";
    }
    if (!converged) {
      for (std::size_t k = 0; k < contributions_.size(); ++k) // (to the path's last state)
        contributions_[k]->restore_history(path_history[k]);
      if (verbose)
        log << "      path increment " << increments + 1 << " failed (" << why
            << "): its length halved\n";
      ds /= 2;
      if (ds < ds_min)
        return give_up(why);
      continue;
    }
    transact(&SystemContribution::commit);
    ++increments;
    result.iterations.push_back(iteration);
    result.lowest = std::min(result.lowest, s);
    result.highest = std::max(result.highest, s);
    x_before = x;
    t_before = t;
    x = y;
    t = s;
    if (iteration <= settings_.easy_iterations)
      ds *= 2;
    // Stable: no negative eigenvalue beyond one per contribution unknown (the last
    // factorization, one Newton correction before the converged state).
    const bool stable = negative < 0 || negative - (n_total - n) <= 0;
    const bool past_fold = unstable_seen;
    unstable_seen = unstable_seen || !stable;
    if (verbosity != Verbosity::quiet)
      log << "    path increment " << increments << ": t = " << std::setprecision(7) << t
          << std::setprecision(6) << " in " << iteration << " iterations"
          << (negative >= 0 ? (stable ? ", stable" : ", unstable") : "") << "\n";
    // The end: a stable state past the failed increment's end, or the first stable state after
    // an unstable one, wherever its time: the start of the next stable branch (the S of a snap:
    // unstable going back, stable going forward again), which the steps can follow forward. (A
    // stable state reached going back, past a corner of the piecewise smooth path, would
    // otherwise lead the path to retrace the history: block ironing N1 short, eps_N 11, back to
    // t = 2e-7.)
    if (stable && (t > beyond || past_fold)) {
      converge_to(x_before, t_before, x, t, out_of_balance, constrained); // (its last evaluation's)
      result.passed = true;
      return result;
    }
  }
  return give_up("not past t = " + std::to_string(beyond) + " at a stable state in " +
                 std::to_string(settings_.max_arc_increments) + " increments");
}

StepRecord StaticSolver::relax_to(double t, Verbosity verbosity, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  StepRecord record;
  record.time = t;
  const int n = assembler_.dofs().n_dofs;
  const int n_total = static_cast<int>(u_.size());
  std::vector<char> constrained;
  Eigen::VectorXd prescribed, f_ext;
  motion_at(t, constrained, prescribed, f_ext);
  restore_converged_history(); // (the converged state's, not the failed attempts')
  transact(&SystemContribution::begin_increment);
  auto fail = [&](const std::string& why) {
    restore_converged_history();
    record.failure = why;
    record.converged = false;
    record.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return record;
  };
  // The first update carries the prescribed increment, as solve_to()'s predictor.
  Eigen::VectorXd increment = Eigen::VectorXd::Zero(n_total);
  for (int d = 0; d < n; ++d)
    if (constrained[d])
      increment[d] = prescribed[d] - u_[d];
  Eigen::VectorXd u = u_, u_start = u_, R_bulk, r(n_total), out_of_balance, damping;
  std::vector<Eigen::Triplet<double>> entries;
  double mu = settings_.relaxation_damping, r0 = 0.0, norm_start = 0.0;
  double mu_accepted = mu, rejected_norm = 0.0; // (the last accepted damping, the last rejection)
  Eigen::VectorXd r_start, du_last; // (the residual where the last update started, the update)
  bool released = false;
  bool retry = false;  // (at an update's start again, after its update was rejected)
  bool saddle = false; // (the last update's K + mu D needed a larger mu to be stable)
  int iteration = 0, rejections = 0;
  const bool verbose = verbosity == Verbosity::verbose;
  while (iteration <= settings_.max_relaxation_iterations) {
    if (stop_requested_ && stop_requested_()) {
      record.interrupted = true;
      return fail("interrupted");
    }
    const SystemAssembler::Result assembled = assembler_.assemble(u.head(n), R_bulk, true);
    double norm = std::numeric_limits<double>::quiet_NaN(), scale = 0.0;
    std::string status;
    if (assembled.valid) {
      const Residual at =
          complete_residual(u, R_bulk, t, constrained, f_ext, r, out_of_balance, entries);
      norm = at.norm;
      scale = at.scale;
      status = at.status;
    }
    const bool usable = assembled.valid && std::isfinite(norm);
    if ((iteration == 0 || retry) && !usable)
      return fail("the converged state does not evaluate");
    // An update that inverts an element, lets |r| grow past 4 times or raises the energy is
    // rejected: from its start again (evaluated again there) with 4 times the damping. Unless
    // |r| grew as much after an update 4 times shorter: a jump of the residual (a slave point
    // handed to another master piece), which no damping makes smaller; the update crosses it,
    // with the damping of the last accepted one.
    const bool jump = usable && rejected_norm > 0 && norm >= 0.9 * rejected_norm;
    // The energy's change along the update, by the trapezoidal rule on the displacements'
    // residual (its gradient): the update is a descent at its start, and must end lower.
    const double energy_change =
        usable && iteration > 1
            ? 0.5 * (r_start.head(n).dot(du_last.head(n)) + r.head(n).dot(du_last.head(n)))
            : 0.0;
    if (iteration > 0 && !released && !retry &&
        (!usable || norm > 4 * norm_start || energy_change > 0) && !jump) {
      if (++rejections > 20)
        return fail("the damped updates are rejected 20 times in a row (mu = " + scientific(mu) +
                    ")");
      rejected_norm = usable ? norm : 0.0;
      mu *= 4;
      if (verbose)
        log << "      relaxation: update rejected ("
            << (usable ? "|r| = " + scientific(norm) : std::string("inverted or not a number"))
            << "), mu = " << scientific(mu) << "\n";
      u = u_start;
      retry = true;
      if (--iteration == 0) { // (the relaxation's start again)
        restore_converged_history();
        transact(&SystemContribution::begin_increment);
      }
      continue;
    }
    if (iteration > 0 && !released && !retry) {
      if (jump)
        mu = mu_accepted;
      else
        mu *= std::min(0.7, norm / norm_start); // (switched evolution relaxation, shrinking)
      mu_accepted = mu;
      rejections = 0;
      rejected_norm = 0.0;
    }
    const bool after_release = released; // (the same state again: no update of its own)
    released = false;
    const double force_floor = settings_.force_tolerance * scale;
    if (iteration > 0 && !retry) {
      if (verbosity != Verbosity::quiet)
        log << "    relaxation " << std::setw(3) << iteration << "  |r| = " << scientific(norm)
            << "  |r|/|r0| = " << scientific(r0 > 0 ? norm / r0 : 0.0)
            << "  mu = " << scientific(mu) << (status.empty() ? "" : "  " + status) << "\n";
      if (after_release)
        record.iterations.back() = {norm, 0.0, 1.0};
      else
        record.iterations.push_back({norm, 0.0, 1.0});
      if ((norm <= settings_.release_tolerance * r0 || norm <= force_floor) &&
          !contributions_settled()) {
        released = true;
        continue;
      }
      if (norm <= settings_.residual_tolerance * r0 || norm <= force_floor) {
        if (saddle || record.unstable_directions > 0)
          return fail("the relaxation converged to an unstable state (its tangent has negative "
                      "eigenvalues beyond the multipliers)");
        // (no state before it: the snap is no secant for the next predictor or path)
        transact(&SystemContribution::accept);
        converge_to(u_, -1.0, u, t, out_of_balance, constrained);
        record.converged = true;
        record.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return record;
      }
      if (iteration == settings_.max_relaxation_iterations)
        break;
    }
    transact(&SystemContribution::accept); // (the iterate that the next update starts from)
    SparseMatrix* K = &system_tangent(entries);
    Eigen::VectorXd rhs = -r;
    if (iteration == 0) {
      rhs -= *K * increment;
      for (int d = 0; d < n; ++d)
        if (constrained[d])
          rhs[d] = 0.0;
      damping = Eigen::VectorXd::Zero(n_total); // D: the displacement block's diagonal
      for (int d = 0; d < n; ++d)
        if (!constrained[d])
          damping[d] = std::abs(K->coeff(d, d));
    }
    // The damped tangent K + mu diag(D, -S) (its pattern holds every diagonal entry). The
    // contributions' unknowns (multipliers of constraints B^T u) are damped by the Schur scale
    // S_i = sum_j B_ji^2 / D_j of the damping they see: a proximal term, without which the
    // constraints' residual, met through the damped displacements alone, would need multiplier
    // updates growing with mu.
    Eigen::VectorXd schur = Eigen::VectorXd::Zero(n_total);
    for (int c = n; c < n_total; ++c)
      for (SparseMatrix::InnerIterator it(*K, c); it; ++it)
        if (it.row() < n && damping[it.row()] > 0)
          schur[c] += it.value() * it.value() / damping[it.row()];
    auto damp = [&](double amount) {
      for (int d = 0; d < n_total; ++d)
        if (damping[d] > 0 || schur[d] > 0)
          K->coeffRef(d, d) += amount * (damping[d] - schur[d]);
    };
    double mu_now = mu < 1e-12 ? 0.0 : mu;
    damp(mu_now);
    eliminate_dofs(*K, constrained);
    // Each update a descent: where K + mu D has a negative eigenvalue beyond the multipliers (the
    // linear solver counts them), mu grows until it has none, so that the updates leave an
    // unstable equilibrium (a saddle of the energy) instead of converging to it.
    saddle = false;
    for (int attempt = 0;; ++attempt) {
      try {
        solver_->factorize(*K);
      } catch (const Error& e) {
        return fail(e.what());
      }
      const int unstable =
          solver_->negative_pivots() >= 0 ? solver_->negative_pivots() - (n_total - n) : 0;
      record.unstable_directions = unstable;
      if (unstable <= 0 || attempt == 30)
        break;
      const double more = std::max(4 * mu_now, 1e-3 * settings_.relaxation_damping);
      damp(more - mu_now);
      mu_now = more;
      mu = more;
      saddle = true;
    }
    Eigen::VectorXd du = solver_->solve(rhs);
    ++n_solves_;
    for (int d = 0; d < n; ++d)
      if (constrained[d])
        du[d] = iteration == 0 ? increment[d] : 0.0;
    if (!du.allFinite())
      return fail("the damped tangent is singular");
    if (iteration == 0 && !retry) {
      r0 = rhs.stableNorm();
      record.iterations.push_back({r0, 0.0, 1.0});
      if (verbosity != Verbosity::quiet)
        log << "    relaxation   0  |r| = " << scientific(r0)
            << " (the predictor's right-hand side)  mu = " << scientific(mu) << "\n";
      norm_start = r0;
    } else if (iteration > 0) {
      norm_start = norm;
    }
    retry = false;
    u_start = u;
    r_start = r;
    du_last = du;
    u = u_start + du;
    ++iteration;
  }
  return fail("the relaxation did not converge in " +
              std::to_string(settings_.max_relaxation_iterations) + " damped updates");
}

double increment_end(double time, double dt, double target, double nominal) {
  return time + dt >= target - 1e-9 * nominal ? target : time + dt;
}

StepRecord StaticSolver::run(int n_steps, const std::function<void(const StepRecord&)>& on_step,
                             Verbosity verbosity, std::ostream& log) {
  MORTISE_CHECK(n_steps >= 1, "the number of steps must be at least 1, got " << n_steps);
  if (std::string free = free_rigid_motions_text(); !free.empty()) {
    StepRecord refused;
    refused.step = 1;
    refused.failure = free;
    refused.fatal = true;
    return refused;
  }
  const double nominal = 1.0 / n_steps;
  double dt = nominal;
  StepRecord last;
  for (int step = 1; step <= n_steps; ++step) {
    const double target = static_cast<double>(step) / n_steps;
    int cutbacks = 0;       // since the step's start or its last continuation
    int all_cutbacks = 0;   // in the step
    int continuations = 0;  // past a fold, in the step
    int arc_increments = 0; // of those continuations
    int relaxations = 0, relaxation_iterations = 0; // in the step, and their damped updates
    double seconds = 0.0;
    const PhaseTimes at_start = phase_times();
    std::vector<int> substeps;               // the iterations of each converged solve of the step
    std::string continued;                   // what the continuations did, for a failure's message
    auto finish = [&](StepRecord& attempt) { // (what run() records of the step)
      attempt.step = step;
      attempt.substep_iterations = substeps;
      attempt.arc_increments = arc_increments;
      attempt.relaxation_iterations = relaxation_iterations;
      attempt.seconds = seconds;
      attempt.times = phase_times() - at_start;
    };
    bool from_path = false; // the state is a continuation's (no solve has reported it)
    // (a continuation's state beyond the step's end is brought back to it by a solve)
    while (time_ != target || from_path) {
      const double t = time_ > target ? target : increment_end(time_, dt, target, nominal);
      if (verbosity != Verbosity::quiet)
        log << "step " << step << "/" << n_steps << "  t = " << t
            << (cutbacks ? "  (cut back " + std::to_string(cutbacks) + "x)" : "")
            << (time_ > target
                    ? "  (back from the path's state at t = " + std::to_string(time_) + ")"
                    : "")
            << "\n";
      const bool back = time_ > target;
      StepRecord attempt = solve_to(t, verbosity, log);
      from_path = from_path && !attempt.converged;
      seconds += attempt.seconds;
      if (!attempt.converged) {
        if (verbosity != Verbosity::quiet)
          log << "  step " << step << " failed at t = " << t << ": " << attempt.failure << "\n";
        const bool exhausted = back || attempt.fatal || ++cutbacks > settings_.max_cutbacks;
        if (exhausted && !back && !attempt.fatal && settings_.max_arc_increments > 0 &&
            continuations < settings_.max_continuations && time_before_ >= 0) {
          // Past a fold: along the path until it passes t at a stable state.
          ++continuations;
          if (verbosity != Verbosity::quiet)
            log << "  step " << step << ": continued along the path from t = " << time_
                << " (arc length)\n";
          const auto clock = std::chrono::steady_clock::now();
          const double from = time_;
          const Continuation path = continue_along_path(t, target, nominal, verbosity, log);
          seconds +=
              std::chrono::duration<double>(std::chrono::steady_clock::now() - clock).count();
          substeps.insert(substeps.end(), path.iterations.begin(), path.iterations.end());
          arc_increments += static_cast<int>(path.iterations.size());
          std::ostringstream what;
          what << "; continued along the path from t = " << from << " for "
               << path.iterations.size() << " increments (t from " << path.lowest << " to "
               << path.highest << ")";
          if (path.passed) {
            all_cutbacks += cutbacks - 1;
            cutbacks = 0;
            dt = nominal;
            from_path = true;
            continue;
          }
          continued +=
              what.str() + ", without passing t = " + std::to_string(t) + ": " + path.failure;
          if (path.interrupted)
            attempt.interrupted = true;
        }
        if (exhausted && !back && !attempt.fatal && !attempt.interrupted &&
            settings_.max_relaxation_iterations > 0 && relaxations < settings_.max_continuations) {
          // The last resort: damped updates down the energy to a stable state at the step's end.
          ++relaxations;
          if (verbosity != Verbosity::quiet)
            log << "  step " << step << ": relaxed to t = " << target << " from t = " << time_
                << " (damped updates)\n";
          StepRecord relaxed = relax_to(target, verbosity, log);
          seconds += relaxed.seconds;
          const int updates = std::max(0, static_cast<int>(relaxed.iterations.size()) - 1);
          relaxation_iterations += updates;
          if (relaxed.converged) {
            all_cutbacks += cutbacks - 1;
            cutbacks = 0;
            dt = nominal;
            last = relaxed;
            continue;
          }
          continued += "; relaxed to t = " + std::to_string(target) + " for " +
                       std::to_string(updates) + " damped updates: " + relaxed.failure;
          if (relaxed.interrupted)
            attempt.interrupted = true;
        }
        if (exhausted) {
          if (attempt.unstable_directions > 0 && !attempt.fatal) {
            std::ostringstream why;
            why << "; the tangent at the start of the last increment (from the state converged "
                   "at t = "
                << time_ << ") has " << attempt.unstable_directions
                << " negative eigenvalue(s) beyond the contact multipliers: that equilibrium is "
                   "unstable, and the discrete problem's path folds or branches near it, which "
                   "smaller increments do not pass";
            attempt.failure += why.str();
          }
          if (back)
            attempt.failure = "the solve back to the step's end from the path's state at t = " +
                              std::to_string(time_) + " did not converge: " + attempt.failure;
          attempt.failure += continued;
          finish(attempt);
          attempt.cutbacks = all_cutbacks + (attempt.fatal || back ? cutbacks : cutbacks - 1);
          return attempt;
        }
        dt = (t - time_) / 2; // (dt may have grown past the increment that failed)
        continue;
      }
      last = attempt;
      substeps.push_back(static_cast<int>(attempt.iterations.size()) - 1);
      if (static_cast<int>(attempt.iterations.size()) <= settings_.easy_iterations)
        dt = std::min(nominal, 2 * dt);
    }
    finish(last);
    last.cutbacks = all_cutbacks + cutbacks;
    on_step(last); // (which reports the step: one line per step, not one here and one there)
  }
  return last;
}

std::string StaticSolver::free_rigid_motions_text() const {
  if (!contributions_.empty()) // (contact may hold a body: its tangent tells)
    return {};
  std::vector<char> constrained;
  Eigen::VectorXd prescribed, f_ext;
  motion_at(1.0, constrained, prescribed, f_ext);
  for (int b = 0; b < static_cast<int>(bodies_.size()); ++b) {
    const std::vector<RigidMotion> free = free_rigid_motions(bodies_, b, dofs(), constrained);
    if (free.empty())
      continue;
    std::string motions;
    for (const RigidMotion& motion : free)
      motions += (motions.empty() ? "" : "; ") + motion.describe();
    return "body \"" + bodies_[b].name + "\" can move as a rigid body (" + motions +
           "): its boundary conditions do not restrain " +
           (free.size() == 1 ? "this motion" : "these motions") +
           ", so its equilibrium has no unique solution; hold a component on a face (or add a "
           "symmetry plane) for each";
  }
  return {};
}

Eigen::Vector3d StaticSolver::face_reaction(int body, const std::string& face) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const int node : bodies_[body].mesh.boundary_nodes(face))
    for (int i = 0; i < 3; ++i) {
      const int d = assembler_.dofs().dof(body, node, i);
      if (!constrained_.empty() && constrained_[d])
        total[i] += reactions_[d];
    }
  return total;
}

StaticSolver::Balance StaticSolver::balance() const {
  const int n = assembler_.dofs().n_dofs;
  Eigen::VectorXd f = external_forces(bodies_, assembler_.dofs(), loads_, time_);
  if (has_follower_loads(loads_))
    add_follower_loads(bodies_, assembler_.dofs(), loads_, time_, u_.head(n), f, nullptr);
  Balance b;
  for (int d = 0; d < n; ++d) {
    b.loads[d % 3] += f[d];
    b.gross[d % 3] += std::abs(f[d]);
    if (d < static_cast<int>(constrained_.size()) && constrained_[d]) {
      b.supports[d % 3] += reactions_[d];
      b.gross[d % 3] += std::abs(reactions_[d]);
    }
  }
  return b;
}

} // namespace mortise
