#include "analysis/static_solver.hpp"

#include "analysis/newton_solver.hpp"
#include "analysis/rigid_modes.hpp"

#include "core/error.hpp"

#include <ostream>

namespace mortise {

StaticSolver::StaticSolver(const std::vector<Body>& bodies, LoadCase loads, NewtonSettings settings,
                           LinearSolverKind solver)
    : settings_(settings), system_(bodies, std::move(loads), solver) {
  path_.x.setZero(system_.n_unknowns());
  path_.out_of_balance.setZero(system_.n_unknowns());
  path_.history = system_.committed_history();
}

void StaticSolver::add_contribution(SystemContribution& contribution) {
  MORTISE_CHECK(path_.t == 0.0 && system_.linear_solves == 0,
                "contributions are added before the first solve");
  system_.add_contribution(contribution);
  path_.x.conservativeResize(system_.n_unknowns());
  path_.x.tail(contribution.n_unknowns()).setZero();
  path_.out_of_balance.setZero(system_.n_unknowns());
  path_.history = system_.committed_history();
}

StepRecord StaticSolver::solve_to(double t, Verbosity verbosity, std::ostream& log) {
  return NewtonSolver(settings_).solve(system_, path_, t, monitor(verbosity, log));
}

StepRecord StaticSolver::run(int n_steps, const std::function<void(const StepRecord&)>& on_step,
                             Verbosity verbosity, std::ostream& log) {
  if (std::string free = free_rigid_motions_text(); !free.empty()) {
    StepRecord refused;
    refused.step = 1;
    refused.failure = free;
    refused.fatal = true;
    return refused;
  }
  return LoadStepper(settings_).run(system_, path_, n_steps, on_step, monitor(verbosity, log));
}

std::string StaticSolver::free_rigid_motions_text() const {
  if (system_.has_contributions()) // (contact may hold a body: its tangent tells)
    return {};
  const std::vector<char> constrained = system_.prescribed(1.0).flags;
  const std::vector<Body>& bodies = system_.bodies();
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    const std::vector<RigidMotion> free = free_rigid_motions(bodies, b, dofs(), constrained);
    if (free.empty())
      continue;
    std::string motions;
    for (const RigidMotion& motion : free)
      motions += (motions.empty() ? "" : "; ") + motion.describe();
    return "body \"" + bodies[b].name + "\" can move as a rigid body (" + motions +
           "): its boundary conditions do not restrain " +
           (free.size() == 1 ? "this motion" : "these motions") +
           ", so its equilibrium has no unique solution; hold a component on a face (or add a "
           "symmetry plane) for each";
  }
  return {};
}

Eigen::Vector3d StaticSolver::face_reaction(int body, const std::string& face) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const int node : system_.bodies()[body].mesh.boundary_nodes(face))
    for (int i = 0; i < 3; ++i) {
      const int d = dofs().dof(body, node, i);
      if (!path_.constrained.empty() && path_.constrained[d])
        total[i] += path_.out_of_balance[d];
    }
  return total;
}

StaticSolver::Balance StaticSolver::balance() const {
  const int n = dofs().n_dofs;
  const std::vector<Body>& bodies = system_.bodies();
  const LoadCase& loads = system_.loads();
  Eigen::VectorXd f = external_forces(bodies, dofs(), loads, path_.t);
  if (has_follower_loads(loads))
    add_follower_loads(bodies, dofs(), loads, path_.t, path_.x.head(n), f, nullptr);
  Balance b;
  for (int d = 0; d < n; ++d) {
    b.loads[d % 3] += f[d];
    b.gross[d % 3] += std::abs(f[d]);
    if (d < static_cast<int>(path_.constrained.size()) && path_.constrained[d]) {
      b.supports[d % 3] += path_.out_of_balance[d];
      b.gross[d % 3] += std::abs(path_.out_of_balance[d]);
    }
  }
  return b;
}

} // namespace mortise
