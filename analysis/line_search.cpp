#include "analysis/line_search.hpp"

#include <algorithm>

namespace mortise {

bool LineSearch::passes(const ResidualEvaluation& trial) const {
  if (!trial.usable())
    return false;
  const double n0 = norm_start_ * norm_start_;
  const bool sufficient =
      trial.norm * trial.norm <= (1 - 2 * settings_.sufficient_decrease * step_) * n0;
  const bool new_branch = trial.state != state_start_ &&
                          (!settings_.end_cycling || seen_.count(trial.state) == 0) &&
                          trial.norm <= settings_.branch_growth * std::max(norm_start_, first_);
  return sufficient || new_branch;
}

double LineSearch::backtrack(const ResidualEvaluation& trial) {
  ++backtracks_;
  double next = step_ / 2;
  if (quadratic_ && trial.usable() &&
      !(settings_.halve_across_branches && trial.state.branches != state_start_.branches)) {
    const double n0 = norm_start_ * norm_start_, ns = trial.norm * trial.norm, s = step_;
    next = std::clamp(n0 * s * s / (ns - n0 + 2 * n0 * s), 0.1 * s, 0.5 * s);
  }
  step_ = next;
  return step_;
}

} // namespace mortise
