#pragma once
// The backtracking line search of Newton's updates on |r| (NewtonSettings: max_line_search,
// sufficient_decrease, end_cycling, branch_growth, halve_across_branches), shared by
// NewtonSolver and ArcLengthContinuation's corrections.
//
// A trial at step length s passes if it decreases |r| enough (Armijo: |r_s|^2 <= (1 - 2 c s)
// |r_0|^2, r_0 the residual where the update started), or if it reaches a discrete state of the
// problem (DiscreteState: the contact active set, the master pieces) not seen before in the
// solve, with |r_s| <= branch_growth max(|r_0|, |r_first|) (|r_first| the solve's first
// residual): the semi-smooth Newton of the augmented Lagrangian then solves another branch of
// its equations, whose residual may be larger, and damping it only slows it. A state seen before
// (cycling: there are finitely many) must decrease |r| like any other, so the free passes end.
// The next trial minimises the quadratic through |r_0|^2, its slope -2 |r_0|^2 (a Newton
// direction) and |r_s|^2, within [0.1 s, 0.5 s] (Dennis and Schnabel, A6.3.1); a trial that is
// not usable (an inverted element, a residual that is not a number) or whose branches changed
// halves s instead: a residual that has jumped says nothing about the curvature of the branch.

#include "analysis/nonlinear_problem.hpp"
#include "analysis/solver_settings.hpp"

#include <set>

namespace mortise {

class LineSearch {
public:
  /// `quadratic`: the next trial from the quadratic model; off: halving only.
  LineSearch(const NewtonSettings& settings, bool quadratic)
      : settings_(settings), quadratic_(quadratic) {}

  /// A new solve: no discrete state seen yet; `first` is |r_first|.
  void begin_solve(double first) {
    seen_.clear();
    first_ = first;
  }
  void set_first_residual(double first) { first_ = first; }
  /// A new update from an iterate with residual norm `norm` and discrete state `state` (now seen).
  void begin_update(double norm, const DiscreteState& state) {
    norm_start_ = norm;
    state_start_ = state;
    seen_.insert(state);
    step_ = 1.0;
    backtracks_ = 0;
  }
  /// Whether the trial at the current step length passes (above).
  bool passes(const ResidualEvaluation& trial) const;
  /// Whether another trial may be made (fewer than max_line_search backtracks so far).
  bool can_backtrack() const { return backtracks_ < settings_.max_line_search; }
  /// Shortens the step after a trial that did not pass; returns the new step length.
  double backtrack(const ResidualEvaluation& trial);

  double step() const { return step_; }
  int backtracks() const { return backtracks_; }
  const DiscreteState& state_start() const { return state_start_; }

private:
  const NewtonSettings& settings_;
  bool quadratic_;
  double first_ = 0.0, norm_start_ = 0.0, step_ = 1.0;
  int backtracks_ = 0;
  DiscreteState state_start_;
  std::set<DiscreteState> seen_;
};

} // namespace mortise
