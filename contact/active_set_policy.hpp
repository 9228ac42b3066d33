#pragma once
// The active set of a contact pair's control points (the paper's (41): lambda_hat_A = lambda_A
// + eps_N g_NA <= 0) and the rules that guide the semi-smooth Newton towards it, as one pure
// function of the trial's values and of what the accepted iterate remembers. The converged
// state obeys (41): every rule only withholds a switch that the next trial offers again.
//
// - Starting contact (`initial_gap`): at a solve's first trial, a pair with no active point
//   takes those with g_NA <= initial_gap (and a support point that near) as active. Without it,
//   a body held only by contact has a singular first tangent (a load-controlled Hertz start:
//   every g_NA > 0). Negative: off.
// - Establishing contact (`growth_limit`, `release_limit`): in a solve that started with no
//   active point, of the points that (41) switches on at a trial only the deepest are taken
//   (lambda_hat_A <= growth_limit times the smallest lambda_hat among them), and of those it
//   switches off only the most tensile are let go (lambda_hat_A >= release_limit times the
//   largest); the others keep their flags. A first solve whose zone is too small lets the
//   surface just outside it penetrate, and taken all at once those points hold the outer rings
//   in tension (the Hertz mesh graded to u = 160: 10 iterations instead of 4); one whose zone is
//   too large (a motion that pushes a body deep into another: the ring's first step) lets go of
//   too many (the ring at 0.035: 18 -> 8 -> 0 active and no convergence; with the limit
//   converged in 8 iterations). Neither withholds the extreme point of its kind. 0: off.
// - Open supports (`open_support`, for slaves whose functions have negative lobes: Lagrange): a
//   control point is active only if its support has been touched in the solve (some projected
//   Gauss point of its support had g_N <= 0 at a trial the iterate continues). Next to a large
//   element g_NA can be negative where the surface is open everywhere (a phantom contact ring on
//   the graded Hertz mesh with L2); a support once touched stays so until the solve ends, so
//   that points at the edge of a zone, whose gaps hover about 0, do not jump on and off.
// - Anti-cycling (`hold_after`): a point whose flag has changed that many times in a solve keeps
//   it (`held`) while the others settle (block ironing: the rows at the block's trailing edge,
//   whose lambda_A and g_NA are both near 0, each switch moving the rest); near convergence the
//   solver lets go of every held point (release_held), which then obeys (41) again and is not
//   held again in that solve. 0: off.

#include <Eigen/Core>

#include <vector>

namespace mortise {

/// The active-set rules' settings (above), per contact pair, with their defaults.
struct ActiveSetSettings {
  double initial_gap = -1.0;
  double growth_limit = 0.7;
  double release_limit = 0.7;
  bool open_support = false;
  int hold_after = 2;
};

/// What the rules remember from one trial for the next, per control point.
struct ActiveSetMemory {
  std::vector<char> touched;  ///< a Gauss point of the support closed (g_N <= 0) in the solve
  std::vector<char> active;   ///< the flags chosen
  std::vector<int> switches;  ///< changes of the flag in the solve
  std::vector<char> held;     ///< kept against (41) by the anti-cycling rule at this trial
  std::vector<char> released; ///< let go by release_held() in the solve (not held again)
  bool establishing = false;  ///< the solve started with no active point
};

/// A trial's values per control point: lambda_hat_A, the projected area A'_A (0: nothing of its
/// support projects: inactive), g_NA, and the smallest g_N among its support's Gauss points.
struct ActiveSetTrial {
  Eigen::VectorXd lambda_hat, projected_area, weighted_gap, nearest;
  /// (41) with lambda_hat <= 0 (augmented Lagrangian), or < 0 (penalty: lambda_A = 0).
  bool strict = false;
};

/// The active flags of a trial and the memory the next trial continues (`start`: the solve's
/// first trial, which continues nothing of `before` but the discrete state's absence).
ActiveSetMemory choose_active_set(const ActiveSetSettings& settings, const ActiveSetTrial& trial,
                                  const ActiveSetMemory& before, bool start);

/// Marks the points that `trial` held as let go in `accepted` (the memory the next trial
/// continues); true if there were any.
bool release_held(const ActiveSetMemory& trial, ActiveSetMemory& accepted);

} // namespace mortise
