#pragma once
// Newton-Raphson with the consistent tangent for one increment of the equilibrium path: from the
// last converged state (PathState) to the state at time t of a NonlinearProblem.
//
// The start is the converged state u_n, or, from the second increment on, the last two
// converged states extrapolated linearly to t while the prescribed motion goes on as before
// (NewtonSettings::extrapolate); the first solve applies what is left of the prescribed
// increment through the tangent (the predictor: K_ff du_f = -r_f - K_fp du_p), so that the free
// unknowns next to a moved face follow it. Each update is damped by the LineSearch (never in the
// prescribed unknowns); after max_line_search backtracks its last trial is taken and Newton goes
// on (the iteration limit and the cutback still apply). The trial after a release is no line
// search trial: the update that follows starts there.
//
// Converged (at iteration k >= 1) when |r_k| <= residual_tolerance |r_0|, or |r_k| <=
// max(force_tolerance F, the round-off of r's assembly) (ResidualEvaluation::floor; F the force
// scale of the state), or |du_k . r_k| <= energy_tolerance
// |du_0 . r_0| with |r_k| <= |r_0|, r_0 the predictor's right-hand side; near convergence
// (release_tolerance) the problem lets go of what it held against its own rules
// (release_held()) and Newton goes on from the same state. It fails on a residual that is not a
// number, an inverted element, divergence (|r| > divergence_factor max(|r_0|, the force floor)),
// a singular tangent (an update beyond singular_factor times the model's size: fatal at the
// first iteration, where a smaller increment cannot help), or too many iterations; a failed
// solve is rolled back (NonlinearProblem::roll_back()) and the path state is unchanged.

#include "analysis/nonlinear_problem.hpp"
#include "analysis/solve_records.hpp"
#include "analysis/solver_settings.hpp"

namespace mortise {

class NewtonSolver {
public:
  explicit NewtonSolver(const NewtonSettings& settings) : settings_(settings) {}

  /// One solve from `path`'s converged state to time t; on convergence `path` advances to it
  /// (the problem committed there). The record's iterations: the predictor's right-hand side,
  /// then one entry per iterate.
  StepRecord solve(NonlinearProblem& problem, PathState& path, double t,
                   const IterationMonitor& monitor) const;

private:
  const NewtonSettings& settings_;
};

/// Moves the path to the converged state x at time t (the problem's committed history with it):
/// the state before it becomes (x_before, t_before).
void advance_path(NonlinearProblem& problem, PathState& path, const Eigen::VectorXd& x_before,
                  double t_before, const Eigen::VectorXd& x, double t,
                  const std::vector<char>& constrained);

} // namespace mortise
