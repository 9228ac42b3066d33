#pragma once
// The settings of the nonlinear solve (the scene's "solver" entry, docs/scene-format.md), every
// constant of its heuristics with its default. What each does is stated where it acts: Newton's
// convergence and predictor in newton_solver.hpp, the line search's rules in line_search.hpp,
// cutback and growth in load_stepper.hpp, the fallbacks in arc_length_continuation.hpp and
// relaxation.hpp.

namespace mortise {

struct NewtonSettings {
  // Newton (newton_solver.hpp). Converged at iteration k >= 1 when |r_k| <= residual_tolerance
  // |r_0| (r_0 the predictor's right-hand side), or |r_k| <= force_tolerance F (F the state's
  // force scale, max(|f_ext|, |R_int|)) or below the round-off of r's assembly (the floor of
  // ResidualEvaluation), or |du_k . r_k| <= energy_tolerance |du_0 . r_0| with |r_k| <= |r_0|.
  // |r| is NonlinearProblem::residual_norm: forces, and constraint rows weighted into forces.
  int max_iterations = 20;
  double residual_tolerance = 1e-10;
  double force_tolerance = 1e-12;
  double energy_tolerance = 1e-22;
  /// |r_k| > divergence_factor max(|r_0|, force_tolerance F) is divergence.
  double divergence_factor = 1e8;
  /// Below release_tolerance |r_0| the problem lets go of what it held against its own rules
  /// (release_held()), not only at convergence, where Newton would have converged to full
  /// precision on a state that it then leaves.
  double release_tolerance = 1e-2;
  /// An update larger than singular_factor times the model's size: a singular tangent.
  double singular_factor = 1e6;
  /// Start from the last two converged states extrapolated to the step's time (off: u_n).
  bool extrapolate = true;

  // The line search (line_search.hpp).
  int max_line_search = 4;           ///< backtracks per update (0: off)
  double sufficient_decrease = 0.1;  ///< c of Armijo's |r_s|^2 <= (1 - 2 c s) |r_0|^2
  bool end_cycling = true;           ///< off: every new discrete state passes (for comparison)
  double branch_growth = 1.0;        ///< infinity: a new discrete state passes whatever its |r|
  bool halve_across_branches = true; ///< off: the quadratic model on every trial (for comparison)

  // The load stepper (load_stepper.hpp).
  int max_cutbacks = 8;
  /// An increment that converges in at most this many iterations doubles the next (up to a step).
  int easy_iterations = 5;
  /// Continuation past a fold (arc_length_continuation.hpp): its increments (0: off), and at
  /// most max_continuations continuations and as many relaxations per step.
  int max_arc_increments = 40;
  int max_continuations = 4;
  /// Relaxation (relaxation.hpp): its damped updates (0: off) and its first damping mu.
  int max_relaxation_iterations = 300;
  double relaxation_damping = 1.0;
};

} // namespace mortise
