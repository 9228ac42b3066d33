#pragma once
// Quasi-static solution by load or displacement steps and Newton-Raphson with the consistent
// tangent. A step that fails (NaN, an inverted element, too many iterations, divergence) is cut
// back by bisection a limited number of times; after easy steps the step grows again.

#include "analysis/boundary_conditions.hpp"
#include "analysis/linear_solver.hpp"
#include "analysis/system_contribution.hpp"

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace mortise {

struct NewtonSettings {
  int max_iterations = 20;
  /// Converged when |r| <= residual_tolerance |r_0| (r_0: the step's first residual), or
  /// |r| <= absolute_tolerance, or the energy norm |du . r| <= energy_tolerance times its first
  /// value. r is the out-of-balance force on the free dofs.
  double residual_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;
  double energy_tolerance = 1e-22;
  /// A residual this many times the first one is divergence.
  double divergence_factor = 1e8;
  int max_cutbacks = 8;
  /// A step that converges in at most this many iterations lets the next one grow (doubling, up
  /// to the nominal step).
  int easy_iterations = 5;
};

enum class Verbosity { quiet, normal, verbose };

struct IterationRecord {
  double residual = 0.0;
  double energy = 0.0;
};

struct StepRecord {
  int step = 0;      ///< 1-based index of the nominal step
  double time = 0.0; ///< pseudo-time reached
  bool converged = false;
  int cutbacks = 0;
  std::vector<IterationRecord> iterations; ///< of the final, successful attempt
  std::string failure;                     ///< why the last attempt failed, if it did
  double seconds = 0.0;
};

class StaticSolver {
public:
  /// Borrows the bodies (which must outlive the solver). Follower loads make the tangent
  /// unsymmetric: the solver is then LU whatever `solver` says.
  StaticSolver(const std::vector<Body>& bodies, LoadCase loads, NewtonSettings settings,
               LinearSolverKind solver = LinearSolverKind::cholesky);

  /// Runs n_steps equal steps from t = 0 to 1. After every converged step `on_step` is called
  /// (write outputs there). Stops at the first step that fails after all cutbacks and returns
  /// its record (converged = false); otherwise the last step's.
  StepRecord run(int n_steps, const std::function<void(const StepRecord&)>& on_step,
                 Verbosity verbosity, std::ostream& log);

  /// Adds what a later stage contributes to the system (borrowed: it must outlive the solver;
  /// call before the first solve). With a contribution the solver is LU: contact makes the
  /// system a saddle point.
  void add_contribution(SystemContribution& contribution);

  /// One Newton solve from the current state to time t (no cutback). Restores the state on failure.
  StepRecord solve_to(double t, Verbosity verbosity, std::ostream& log);

  /// The last converged state: the displacements (the first dofs().n_dofs entries), then the
  /// unknowns of the contributions in the order they were added.
  const Eigen::VectorXd& displacement() const { return u_; }
  /// Where the unknowns of the k-th contribution start in displacement().
  int contribution_offset(int k) const { return offsets_[k]; }
  /// The out-of-balance force R_int + R_contributions - f_ext of the last converged state:
  /// reactions at prescribed dofs, ~0 elsewhere (displacement entries first, as in displacement()).
  const Eigen::VectorXd& out_of_balance() const { return reactions_; }
  /// Sum of the reactions over the nodes of a named face of a body.
  Eigen::Vector3d face_reaction(int body, const std::string& face) const;
  const DofMap& dofs() const { return assembler_.dofs(); }
  int n_solves() const { return n_solves_; }
  std::string linear_solver_name() const { return solver_->name(); }

private:
  const std::vector<Body>& bodies_;
  LoadCase loads_;
  NewtonSettings settings_;
  SystemAssembler assembler_;
  std::unique_ptr<LinearSolver> solver_;
  std::vector<SystemContribution*> contributions_;
  std::vector<int> offsets_;
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> full_tangent_; ///< with the contributions
  Eigen::VectorXd u_;
  Eigen::VectorXd reactions_;
  double time_ = 0.0;
  int n_solves_ = 0;
};

} // namespace mortise
