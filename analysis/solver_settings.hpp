#pragma once
// The settings of the nonlinear solve (the scene's "solver" entry, docs/scene-format.md): Newton
// and its line search (NewtonSolver, LineSearch), the load stepper's cutback and growth
// (LoadStepper), and its fallbacks, continuation past a fold (ArcLengthContinuation) and
// relaxation (Relaxation). Every heuristic's constant is here, with its default.

namespace mortise {

struct NewtonSettings {
  int max_iterations = 20;
  /// Converged (at iteration k >= 1) when |r_k| <= residual_tolerance |r_0|, or
  /// |r_k| <= force_tolerance F, or the energy norm |du_k . r_k| <= energy_tolerance |du_0 . r_0|
  /// with |r_k| <= |r_0| (a huge tangent makes the energy small whatever the residual).
  /// r is the out-of-balance force on the free dofs (and the contributions' own equations), r_0
  /// the predictor's right-hand side (the load increment plus the prescribed increment through
  /// the tangent), F the force scale of the state: max(|f_ext|, |R_int|) over every dof, so that
  /// no tolerance depends on the units. Norms are computed without underflow (stableNorm).
  double residual_tolerance = 1e-10;
  double force_tolerance = 1e-12;
  double energy_tolerance = 1e-22;
  /// |r_k| > divergence_factor max(|r_0|, force_tolerance F) is divergence; it is tested before
  /// any convergence test, as is a residual that is not finite.
  double divergence_factor = 1e8;
  /// Backtracking line search on |r|: a Newton update that inverts an element, gives a residual
  /// that is not finite, or lowers |r| by less than the sufficient decrease (Armijo:
  /// |r_s|^2 <= (1 - 2 sufficient_decrease s) |r_0|^2) is shortened up to max_line_search
  /// times (0: off), each trial the minimiser of a quadratic model of |r|^2 between 0.1 and 0.5
  /// of the last. (On a C0 master slave points cross the master's edges on the way: the residual
  /// is piecewise smooth, and a full step that barely lowers |r| is common.) The prescribed dofs
  /// are not damped. An update that changes a contribution's discrete state (DiscreteState: the
  /// contact active set, and the master piece that carries each slave point) is let through:
  /// the semi-smooth Newton of the augmented Lagrangian then solves another branch of its
  /// equations, whose residual may be larger than the last iterate's, and damping it only slows
  /// it. (A slave point handed over to the next piece of a C0 master changes its gap by a jump.
  /// Block ironing with N1 stalled at such jumps while only the active set counted: |r| fell
  /// along the update as Newton predicts, jumped up where a point changed pieces, and the line
  /// search cut every update short of the jump, beyond which the solution lay.) Two rules bound
  /// these free passes. The anti-cycling rule (end_cycling): only a discrete state not yet seen
  /// in the step's iterations is let through so; a return to an earlier one must pass the
  /// sufficient decrease like any other update. There are finitely many states, so the free
  /// passes end and the descent of the line search takes over. The growth rule: a new state
  /// whose |r| exceeds branch_growth times the larger of |r| at the update's start and |r_0| is
  /// damped too (block ironing with N1: a chain of new active sets, each with a larger residual,
  /// 0.1 -> 0.7 -> 5 -> 14, led into inverted elements). A trial damped so, whose branches (the
  /// master pieces) differ from the update's start, halves the step (halve_across_branches):
  /// the quadratic model through its residual, which has jumped, would take its bound 0.1 in
  /// front of the jump. (Across a change of the flags alone, the active set, the residual is
  /// continuous, the augmented Lagrangian (14) being C1, and the model holds.) Fallback: where no
  /// trial is good, the smallest valid trial is taken and Newton goes on (the iteration limit and
  /// the cutback still apply).
  int max_line_search = 4;
  double sufficient_decrease = 0.1;
  bool end_cycling = true;    ///< off: every new discrete state passes (for comparison)
  double branch_growth = 1.0; ///< infinity: a new discrete state passes whatever its residual
  bool halve_across_branches = true; ///< off: the quadratic model on every trial (for comparison)
  /// Once |r| <= release_tolerance |r_0| (or at convergence), the contributions are asked to let
  /// go of the discrete state they held against their own rules
  /// (SystemContribution::release_held(): the contact points kept from cycling); where they did,
  /// the state is evaluated again and Newton goes on. Not only at convergence: Newton would
  /// otherwise converge to full precision on a state that it then leaves.
  double release_tolerance = 1e-2;
  /// A displacement update larger than this many times the model's size is a singular tangent.
  double singular_factor = 1e6;
  /// Predictor: from the second step on, Newton starts from the last two converged states
  /// extrapolated linearly to the step's time (u_n + (t - t_n) / (t_n - t_n-1) (u_n - u_n-1), the
  /// contributions' unknowns too), and the tangent predictor applies what is left of the
  /// prescribed increment from there. A steady motion (ironing: the block slides at a constant
  /// rate) then starts each step near its answer. Where the extrapolated state inverts an
  /// element, the step starts from u_n. Off: always from u_n.
  bool extrapolate = true;
  int max_cutbacks = 8;
  /// Continuation past a fold (0: off). A step that fails after max_cutbacks (not fatally, and
  /// not the first increment of a run: the path's direction is that of the last increment) is
  /// continued along its equilibrium path from the last converged state: the unknowns and the
  /// pseudo-time t, the prescribed dofs at their values g(t), each increment a Newton solve of
  /// the equilibrium and Riks' normal plane d . (x - x_n) = ds (d the direction of the last
  /// increment, unit in the displacements, prescribed ones included; its length ds first that of
  /// the last converged increment scaled to the failed one's time, halved after a failed
  /// increment, doubled after an easy one), by bordering: K a = -r, K b = -dr/dt with
  /// dr/dt = K g'(t) - f'(t), one factorization, and the line search of the Newton updates on
  /// the corrections. The contributions start from their history at the converged state. Where
  /// the path turns back (a fold: the solid snaps under the prescribed motion) t falls, and rises
  /// again on the next stable branch. The continuation ends at the first state whose tangent is
  /// stable (no negative eigenvalue beyond the contributions' unknowns, where the linear solver
  /// counts them) past the failed increment's end, or after an unstable one (the start of the
  /// next stable branch, wherever its time), and the steps go on from there (a state past the
  /// step's end is brought back to it by a Newton solve at the step's time), or fails after
  /// this many increments, or when ds falls below 1e-4 of its start. At most
  /// max_continuations per step.
  int max_arc_increments = 40;
  int max_continuations = 4;
  /// Relaxation, the last resort (0: off): a step that fails after its cutbacks and
  /// continuations (or on a run's first increment, where no path's direction is known) is
  /// solved at its end by pseudo-transient continuation (Kelley and Keyes 1998): from the last
  /// converged state, updates (K + mu diag(D, -S)) du = -r, D the diagonal of the displacement
  /// block of the first tangent, S_i = sum_j B_ji^2 / D_j on the contributions' unknowns (B their
  /// coupling to the displacements: a proximal term on the multipliers). mu is first
  /// `relaxation_damping`, then mu min(0.7, |r_k| / |r_k-1|) after each accepted update (switched
  /// evolution relaxation: mu -> 0 and Newton's convergence near the solution); times 4 after an
  /// update that inverts an element, lets |r| grow past 4 times, or raises the energy (its change
  /// along the update by the trapezoidal rule on r . du, r being its gradient; from the second
  /// update on, the first carrying the prescribed increment). Where |r| grows as much after an
  /// update 4 times shorter, the residual jumps (a slave point handed to another master piece),
  /// and the update crosses the jump. mu is also raised wherever K + mu D has a negative
  /// eigenvalue beyond the contributions' unknowns. The damped updates are the implicit steps of
  /// a damped motion: each a descent, they go down the energy across the snap that a fold of the
  /// static path is, to the stable state the solid snaps to, not to an unstable equilibrium. At
  /// most this many updates, 20 rejections in a row, and max_continuations relaxations per step.
  int max_relaxation_iterations = 300;
  double relaxation_damping = 1.0;
  /// A step that converges in at most this many iterations lets the next one grow (doubling, up
  /// to the nominal step). A failed attempt is retried with half of its own increment.
  int easy_iterations = 5;
};

} // namespace mortise
