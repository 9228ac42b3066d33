#pragma once
// Relaxation, the load stepper's last resort (NewtonSettings: max_relaxation_iterations,
// relaxation_damping): a step that fails after its cutbacks and continuations (or on a run's
// first increment, where no path's direction is known) is solved at its end by pseudo-transient
// continuation (Kelley and Keyes 1998) from the last converged state: updates
// (K + mu diag(D, -S)) du = -r, D the diagonal of the primary block of the first tangent,
// S_i = sum_j B_ji^2 / D_j on the constraint unknowns (B their coupling to the primary ones: a
// proximal term on the multipliers). mu is first relaxation_damping, then mu min(0.7,
// |r_k| / |r_k-1|) after each accepted update (switched evolution relaxation: mu -> 0 and
// Newton's convergence near the solution); times 4 after an update that inverts an element, lets
// |r| grow past 4 times, or raises the energy (its change along the update by the trapezoidal
// rule on r . du, r being its gradient; from the second update on, the first carrying the
// prescribed increment). Where |r| grows as much after an update 4 times shorter, the residual
// jumps (a slave point handed to another master piece), and the update crosses the jump. mu is
// also raised wherever K + mu D has a negative eigenvalue beyond the constraint unknowns. The
// damped updates are the implicit steps of a damped motion: each a descent, they go down the
// energy across the snap that a fold of the static path is, to the stable state the solid snaps
// to, not to an unstable equilibrium. At most max_relaxation_iterations updates and 20
// rejections in a row; convergence as NewtonSolver's (residual and force tolerances).

#include "analysis/nonlinear_problem.hpp"
#include "analysis/solve_records.hpp"
#include "analysis/solver_settings.hpp"

namespace mortise {

class Relaxation {
public:
  explicit Relaxation(const NewtonSettings& settings) : settings_(settings) {}

  /// Relaxes from `path`'s converged state to time t; on convergence `path` moves there (with
  /// no state before it: the snap is no secant for the next predictor or path). The record's
  /// iterations are the damped updates (the first entry: the first update's right-hand side).
  StepRecord relax(NonlinearProblem& problem, PathState& path, double t,
                   const IterationMonitor& monitor) const;

private:
  const NewtonSettings& settings_;
};

} // namespace mortise
