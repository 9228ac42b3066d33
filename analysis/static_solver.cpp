#include "analysis/static_solver.hpp"

#include "geometry/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>

namespace mortise {

StaticSolver::StaticSolver(const std::vector<Body>& bodies, LoadCase loads, NewtonSettings settings,
                           LinearSolverKind solver)
    : bodies_(bodies), loads_(std::move(loads)), settings_(settings), assembler_(bodies),
      solver_(make_linear_solver(has_follower_loads(loads_) ? LinearSolverKind::lu : solver)) {
  u_.setZero(assembler_.dofs().n_dofs);
  reactions_.setZero(assembler_.dofs().n_dofs);
}

void StaticSolver::add_contribution(SystemContribution& contribution) {
  MORTISE_CHECK(time_ == 0.0 && n_solves_ == 0, "contributions are added before the first solve");
  offsets_.push_back(static_cast<int>(u_.size()));
  contributions_.push_back(&contribution);
  u_.conservativeResize(u_.size() + contribution.n_unknowns());
  u_.tail(contribution.n_unknowns()).setZero();
  reactions_.setZero(u_.size());
  if (solver_->name().find("LU") == std::string::npos)
    solver_ = make_linear_solver(LinearSolverKind::lu);
}

namespace {

/// The bulk tangent (n x n) embedded in the system of all unknowns, plus the contributions'
/// entries. Returns true if the pattern differs from `K`'s previous one.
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
  const bool changed =
      next.nonZeros() != K.nonZeros() || next.rows() != K.rows() ||
      !std::equal(next.outerIndexPtr(), next.outerIndexPtr() + n_total + 1, K.outerIndexPtr()) ||
      !std::equal(next.innerIndexPtr(), next.innerIndexPtr() + next.nonZeros(), K.innerIndexPtr());
  K = std::move(next);
  return changed;
}

} // namespace

StepRecord StaticSolver::solve_to(double t, Verbosity verbosity, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  StepRecord record;
  record.time = t;
  const int n = assembler_.dofs().n_dofs;
  const int n_total = static_cast<int>(u_.size());
  std::vector<char> constrained;
  Eigen::VectorXd prescribed;
  prescribed_dofs(bodies_, assembler_.dofs(), loads_, t, constrained, prescribed);
  constrained.resize(n_total, 0);
  Eigen::VectorXd f_ext = Eigen::VectorXd::Zero(n_total);
  f_ext.head(n) = external_forces(bodies_, assembler_.dofs(), loads_, t);
  Eigen::VectorXd u = u_;
  for (int d = 0; d < n; ++d)
    if (constrained[d])
      u[d] = prescribed[d];
  const bool follower = has_follower_loads(loads_);
  Eigen::VectorXd R_bulk, R(n_total);
  std::vector<Eigen::Triplet<double>> entries;
  double r0 = 0.0, e0 = 0.0;
  auto fail = [&](const std::string& why) {
    record.failure = why;
    record.converged = false;
    record.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return record;
  };
  for (int iteration = 0; iteration <= settings_.max_iterations; ++iteration) {
    const SystemAssembler::Result assembled = assembler_.assemble(u.head(n), R_bulk, true);
    if (!assembled.valid)
      return fail("element " + std::to_string(assembled.element) + " of body \"" +
                  bodies_[assembled.body].name + "\" is inverted (det F <= 0)");
    R.setZero();
    R.head(n) = R_bulk;
    entries.clear();
    std::string status;
    for (std::size_t k = 0; k < contributions_.size(); ++k) {
      contributions_[k]->add(u, offsets_[k], {iteration, t}, R, &entries);
      status += (status.empty() ? "" : ", ") + contributions_[k]->status();
    }
    Eigen::VectorXd f = f_ext;
    if (follower) {
      Eigen::VectorXd f_u = f.head(n);
      add_follower_loads(bodies_, assembler_.dofs(), loads_, t, u.head(n), f_u, &assembler_);
      f.head(n) = f_u;
    }
    Eigen::VectorXd r = R - f;
    const Eigen::VectorXd out_of_balance = r;
    for (int d = 0; d < n; ++d)
      if (constrained[d])
        r[d] = 0.0;
    const double norm = r.norm();
    if (!std::isfinite(norm))
      return fail("the residual is not a number");
    if (iteration == 0)
      r0 = norm;
    const bool residual_small =
        norm <= settings_.residual_tolerance * r0 || norm <= settings_.absolute_tolerance;
    const bool energy_small = iteration > 0 && !record.iterations.empty() &&
                              record.iterations.back().energy <= settings_.energy_tolerance * e0;
    if (verbosity != Verbosity::quiet) {
      log << "    iteration " << std::setw(2) << iteration << "  |r| = " << std::scientific
          << std::setprecision(3) << norm;
      if (iteration)
        log << "  |r|/|r0| = " << (r0 > 0 ? norm / r0 : 0.0);
      log << (status.empty() ? "" : "  " + status) << "\n" << std::defaultfloat;
    }
    if (iteration > 0 && (residual_small || energy_small)) {
      record.iterations.push_back({norm, 0.0});
      u_ = u;
      reactions_ = out_of_balance;
      time_ = t;
      record.converged = true;
      record.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return record;
    }
    if (iteration > 0 && norm > settings_.divergence_factor * std::max(r0, 1e-300))
      return fail("Newton diverges: |r| = " + std::to_string(norm));
    if (iteration == settings_.max_iterations)
      return fail("no convergence in " + std::to_string(settings_.max_iterations) +
                  " iterations, |r| = " + std::to_string(norm));
    SparseMatrix* K = &assembler_.tangent();
    if (!contributions_.empty()) {
      if (combine_tangent(*K, entries, n_total, full_tangent_))
        solver_->reset();
      K = &full_tangent_;
    }
    eliminate_dofs(*K, constrained);
    try {
      solver_->factorize(*K);
    } catch (const Error& e) {
      return fail(e.what());
    }
    const Eigen::VectorXd du = solver_->solve(-r);
    ++n_solves_;
    const double energy = std::abs(du.dot(r));
    if (iteration == 0)
      e0 = energy;
    record.iterations.push_back({norm, energy});
    u += du;
  }
  return fail("no convergence");
}

StepRecord StaticSolver::run(int n_steps, const std::function<void(const StepRecord&)>& on_step,
                             Verbosity verbosity, std::ostream& log) {
  MORTISE_CHECK(n_steps >= 1, "the number of steps must be at least 1, got " << n_steps);
  const double nominal = 1.0 / n_steps;
  double dt = nominal;
  StepRecord last;
  for (int step = 1; step <= n_steps; ++step) {
    const double target = static_cast<double>(step) / n_steps;
    int cutbacks = 0;
    double seconds = 0.0;
    while (time_ < target - 1e-14) {
      const double t = std::min(target, time_ + dt);
      if (verbosity != Verbosity::quiet)
        log << "step " << step << "/" << n_steps << "  t = " << t
            << (cutbacks ? "  (cut back " + std::to_string(cutbacks) + "x)" : "") << "\n";
      StepRecord attempt = solve_to(t, verbosity, log);
      seconds += attempt.seconds;
      if (!attempt.converged) {
        if (verbosity != Verbosity::quiet)
          log << "  step " << step << " failed at t = " << t << ": " << attempt.failure << "\n";
        if (++cutbacks > settings_.max_cutbacks) {
          attempt.step = step;
          attempt.cutbacks = cutbacks - 1;
          attempt.seconds = seconds;
          return attempt;
        }
        dt /= 2;
        continue;
      }
      last = attempt;
      if (static_cast<int>(attempt.iterations.size()) <= settings_.easy_iterations)
        dt = std::min(nominal, 2 * dt);
    }
    last.step = step;
    last.cutbacks = cutbacks;
    last.seconds = seconds;
    if (verbosity != Verbosity::quiet)
      log << "  step " << step << "/" << n_steps << " converged in " << last.iterations.size() - 1
          << " iterations (" << std::setprecision(3) << seconds << " s)\n";
    on_step(last);
  }
  return last;
}

Eigen::Vector3d StaticSolver::face_reaction(int body, const std::string& face) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const int node : bodies_[body].mesh.boundary_nodes(face))
    for (int i = 0; i < 3; ++i)
      total[i] += reactions_[assembler_.dofs().dof(body, node, i)];
  return total;
}

} // namespace mortise
