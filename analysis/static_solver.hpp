#pragma once
// Quasi-static solution by load or displacement steps and Newton-Raphson with the consistent
// tangent. Each step starts with a consistent predictor (the prescribed increment applied through
// the tangent of the last converged state) and damps its iterations by a backtracking line search.
// A step that fails (NaN, an inverted element, too many iterations, divergence) is cut back by
// bisection a limited number of times; after easy steps the step grows again. A singular tangent
// at a step's start (an unrestrained rigid body mode) does not depend on the step size: it ends
// the run at once. A step that fails after every cutback from an unstable equilibrium (its
// tangent with more negative eigenvalues than contact multipliers, where the linear solver
// counts them) says so: smaller increments do not pass a fold of the discrete path.
// Such a step is continued along its equilibrium path instead (an arc length with the
// prescribed motion's time as an unknown, Riks' normal plane), back in time where the path
// turns back and on until it passes the failed increment's end at a stable state; the steps go
// on from there. Where that does not pass either, a relaxation (damped updates, pseudo-transient
// continuation) takes the state down the energy across the snap to a stable state at the step's
// end.

#include "analysis/boundary_conditions.hpp"
#include "analysis/linear_solver.hpp"
#include "analysis/phase_times.hpp"
#include "analysis/system_contribution.hpp"

#include <any>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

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

enum class Verbosity { quiet, normal, verbose };

struct IterationRecord {
  double residual = 0.0;
  double energy = 0.0;
  double step_length = 1.0; ///< the line search's factor of the update that led here
};

struct StepRecord {
  int step = 0;      ///< 1-based index of the nominal step
  double time = 0.0; ///< pseudo-time reached
  bool converged = false;
  int cutbacks = 0;
  std::vector<IterationRecord> iterations; ///< of the final, successful attempt
  /// From run(): the Newton iterations of every converged solve of the step, in order (one
  /// entry, that of `iterations`, unless the step was cut back into several increments; a failed
  /// step: those of its increments that converged before it failed).
  std::vector<int> substep_iterations;
  std::string failure; ///< why the last attempt failed, if it did
  bool fatal = false;  ///< a failure that a smaller step cannot mend (a singular first tangent)
  bool interrupted = false; ///< stopped on request (set_stop_request) before it converged
  /// The negative eigenvalues of the tangent where the attempt started, beyond one per unknown
  /// of the contributions (a stable saddle point of displacements and contact multipliers has
  /// exactly that many: the second-order condition of a constrained minimum); > 0: the state it
  /// started from is an unstable equilibrium. -1 where the linear solver does not count them.
  int unstable_directions = -1;
  /// From run(): the increments along the path by continuation past a fold in the step (their
  /// Newton iterations are among substep_iterations).
  int arc_increments = 0;
  /// From run(): the damped updates of the relaxations in the step (NewtonSettings::
  /// max_relaxation_iterations), not among substep_iterations.
  int relaxation_iterations = 0;
  double seconds = 0.0;
  PhaseTimes times; ///< spent in each phase by the step (its failed attempts too), from run()
};

/// Where an increment of size dt from `time` ends within a step that ends at `target` (of size
/// `nominal`): at the target if it reaches it or falls short of it by less than 1e-9 of a step.
/// (Increments halved by cutbacks and doubled again add up to the target only up to rounding;
/// the sliver left, of the order of 1e-14, would be a Newton solve of its own.)
double increment_end(double time, double dt, double target, double nominal);

class StaticSolver {
public:
  /// Borrows the bodies (which must outlive the solver). Follower loads make the tangent
  /// unsymmetric: the solver is then LU whatever `solver` says.
  StaticSolver(const std::vector<Body>& bodies, LoadCase loads, NewtonSettings settings,
               LinearSolverKind solver = LinearSolverKind::cholesky);

  /// Runs n_steps equal steps from t = 0 to 1. After every converged step `on_step` is called
  /// (write outputs there). Stops at the first step that fails after all cutbacks and returns
  /// its record (converged = false); otherwise the last step's. A scene without contributions
  /// whose boundary conditions leave a body free to move rigidly fails (fatal) before solving.
  StepRecord run(int n_steps, const std::function<void(const StepRecord&)>& on_step,
                 Verbosity verbosity, std::ostream& log);

  /// Adds what a later stage contributes to the system (borrowed: it must outlive the solver;
  /// call before the first solve). Contact makes the system a symmetric saddle point: the solver
  /// is then symmetric indefinite (MUMPS LDL^T, or LU without MUMPS), or LU if it was already.
  void add_contribution(SystemContribution& contribution);

  /// Asked before every Newton iteration: if it returns true, the step stops unconverged with
  /// `interrupted` set (the converged steps stay as they are).
  void set_stop_request(std::function<bool()> stop) { stop_requested_ = std::move(stop); }

  /// One Newton solve from the current state to time t (no cutback). Restores the state on failure.
  StepRecord solve_to(double t, Verbosity verbosity, std::ostream& log);

  struct Continuation {
    bool passed = false;
    std::vector<int> iterations;        ///< of each converged increment along the path
    double lowest = 0.0, highest = 0.0; ///< the range of t the path went through
    std::string failure;                ///< why it did not pass, if it did not
    bool interrupted = false;           ///< stopped on request (set_stop_request)
  };
  /// Continuation along the equilibrium path from the last converged state until it passes
  /// `beyond` at a stable state, which becomes the converged state (NewtonSettings::
  /// max_arc_increments); an increment that would end past `end` (the step's) is shortened.
  /// `nominal`: the size of a step, the most an increment's t may change.
  Continuation continue_along_path(double beyond, double end, double nominal, Verbosity verbosity,
                                   std::ostream& log);

  /// Relaxation to time t from the last converged state (NewtonSettings::
  /// max_relaxation_iterations); its iterations are the damped updates (the first entry: the
  /// first update's right-hand side). Restores the state on failure.
  StepRecord relax_to(double t, Verbosity verbosity, std::ostream& log);

  /// The last converged state: the displacements (the first dofs().n_dofs entries), then the
  /// unknowns of the contributions in the order they were added.
  const Eigen::VectorXd& displacement() const { return u_; }
  /// Where the unknowns of the k-th contribution start in displacement().
  int contribution_offset(int k) const { return offsets_[k]; }
  /// The out-of-balance force R_int + R_contributions - f_ext of the last converged state:
  /// reactions at prescribed dofs, ~0 elsewhere (displacement entries first, as in displacement()).
  const Eigen::VectorXd& out_of_balance() const { return reactions_; }
  /// Sum of the reactions over the constrained dofs of a named face of a body.
  Eigen::Vector3d face_reaction(int body, const std::string& face) const;
  /// The reaction (and moment) on a group of constrained dofs in the last converged state.
  Reaction reaction(const ReactionGroup& group) const {
    return mortise::reaction(group, bodies_, dofs(), reactions_, u_);
  }
  /// The global force balance of the last converged state: the sum of the support reactions
  /// (the out-of-balance force at the prescribed dofs) and of the external loads at its time
  /// (follower pressures on the deformed faces included). With contact on rigid masters, their
  /// forces on the bodies complete the balance (the caller adds them).
  struct Balance {
    Eigen::Vector3d supports = Eigen::Vector3d::Zero();
    Eigen::Vector3d loads = Eigen::Vector3d::Zero();
    /// Per direction, the sum of the magnitudes of every support and load entry: the scale of
    /// the balance (supports of two bodies that press on each other cancel in `supports`).
    Eigen::Vector3d gross = Eigen::Vector3d::Zero();
  };
  Balance balance() const;
  const DofMap& dofs() const { return assembler_.dofs(); }
  int n_solves() const { return n_solves_; }
  /// The entries of the bulk tangent's pattern (without the contributions' unknowns).
  long bulk_tangent_nonzeros() const { return assembler_.tangent().nonZeros(); }
  std::string linear_solver_name() const { return solver_->name(); }

private:
  /// The residual at (u, t) once the bulk's part R_bulk is known: the contributions' parts
  /// (their tangent entries into `entries`) and the external loads f_ext (follower loads added
  /// at u). r is zero at the constrained dofs, out_of_balance keeps them (the reactions); the
  /// norm is NaN unless every entry is finite.
  struct Residual {
    double norm = 0.0, scale = 0.0; ///< |r|, and the force scale max(|f|, |R_bulk|)
    std::string status;             ///< the contributions' status lines
    DiscreteState state;            ///< the contributions' discrete states
  };
  Residual complete_residual(const Eigen::VectorXd& u, const Eigen::VectorXd& R_bulk, double time,
                             const std::vector<char>& constrained, const Eigen::VectorXd& f_ext,
                             Eigen::VectorXd& r, Eigen::VectorXd& out_of_balance,
                             std::vector<Eigen::Triplet<double>>& entries);

  /// The prescribed dofs (their flags over all unknowns and values) and external loads at t.
  void motion_at(double t, std::vector<char>& constrained, Eigen::VectorXd& prescribed,
                 Eigen::VectorXd& f_ext) const;
  /// The tangent of the last assembly over all unknowns: the bulk's with the contributions'
  /// `entries` (full_tangent_, whose pattern change resets the solver's analysis).
  SparseMatrix& system_tangent(std::vector<Eigen::Triplet<double>>& entries);
  /// Whether no contribution held anything at its last trial (SystemContribution::
  /// release_held(), which lets go of it).
  bool contributions_settled();
  /// Names the body and the motions where the prescribed dofs leave rigid-body motions of a body
  /// free (rigid_modes.hpp), empty if none; only without contributions, which may hold bodies.
  std::string free_rigid_motions_text() const;
  /// One transaction (SystemContribution) on every contribution.
  void transact(void (SystemContribution::*transaction)());
  /// The contributions' history at the last converged state (where continuation and relaxation
  /// start), as converged_history_ keeps it.
  void restore_converged_history();
  /// u at time t becomes the converged state, `before` (at time_before) the one before it, with
  /// its reactions and prescribed dofs; the contributions keep their history there.
  void converge_to(const Eigen::VectorXd& before, double time_before, const Eigen::VectorXd& u,
                   double t, const Eigen::VectorXd& reactions,
                   const std::vector<char>& constrained);

  std::function<bool()> stop_requested_;
  const std::vector<Body>& bodies_;
  LoadCase loads_;
  NewtonSettings settings_;
  SystemAssembler assembler_;
  LinearSolverKind solver_kind_;
  std::unique_ptr<LinearSolver> solver_;
  std::vector<SystemContribution*> contributions_;
  std::vector<int> offsets_;
  std::vector<std::any> converged_history_; ///< per contribution, at the last converged state
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> full_tangent_; ///< with the contributions
  Eigen::VectorXd u_;
  Eigen::VectorXd u_before_;  ///< the converged state before u_ (the extrapolating predictor)
  double time_before_ = -1.0; ///< its time (< 0: none yet)
  Eigen::VectorXd reactions_;
  std::vector<char> constrained_; ///< the prescribed dofs of the last converged state
  double time_ = 0.0;
  double model_size_ = 0.0; ///< the diagonal of the bodies' reference bounding box
  int n_solves_ = 0;
};

} // namespace mortise
