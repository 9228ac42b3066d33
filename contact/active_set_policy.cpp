#include "contact/active_set_policy.hpp"

#include <algorithm>

namespace mortise {

namespace {

/// Establishing contact: of the switches that (41) makes, the deepest new points and the most
/// tensile old ones; the others keep their flags (`last`).
void limit_growth_and_release(const ActiveSetSettings& settings, const Eigen::VectorXd& lambda_hat,
                              const std::vector<char>& last, std::vector<char>& active) {
  double deepest = 0.0, most_tensile = 0.0;
  for (std::size_t a = 0; a < active.size(); ++a)
    if (active[a] != last[a]) {
      deepest = std::min(deepest, lambda_hat[a]);
      most_tensile = std::max(most_tensile, lambda_hat[a]);
    }
  for (std::size_t a = 0; a < active.size(); ++a)
    if (active[a] != last[a] &&
        (active[a]
             ? settings.growth_limit > 0 && lambda_hat[a] > settings.growth_limit * deepest
             : settings.release_limit > 0 && lambda_hat[a] < settings.release_limit * most_tensile))
      active[a] = last[a];
}

} // namespace

ActiveSetMemory choose_active_set(const ActiveSetSettings& settings, const ActiveSetTrial& trial,
                                  const ActiveSetMemory& before, bool start) {
  const int n = static_cast<int>(trial.lambda_hat.size());
  const auto sized = [n](const auto& v) { return static_cast<int>(v.size()) == n; };
  ActiveSetMemory now;
  now.touched = start || !sized(before.touched) ? std::vector<char>(n, 0) : before.touched;
  for (int a = 0; a < n; ++a)
    now.touched[a] = now.touched[a] || trial.nearest[a] <= 0;
  // (41), with open_support on touched supports only.
  now.active.assign(n, 0);
  for (int a = 0; a < n; ++a)
    now.active[a] = trial.projected_area[a] > 0 &&
                    (trial.strict ? trial.lambda_hat[a] < 0 : trial.lambda_hat[a] <= 0) &&
                    (!settings.open_support || now.touched[a]);
  const bool none_active =
      std::none_of(now.active.begin(), now.active.end(), [](char c) { return c; });
  const std::vector<char>& last = before.active;
  now.establishing = start ? none_active : before.establishing;
  if (!start && now.establishing && sized(last))
    limit_growth_and_release(settings, trial.lambda_hat, last, now.active);
  if (start && settings.initial_gap >= 0 && none_active)
    for (int a = 0; a < n; ++a)
      if (trial.projected_area[a] > 0 && trial.weighted_gap[a] <= settings.initial_gap &&
          trial.nearest[a] <= settings.initial_gap)
        now.active[a] = 1;
  // Anti-cycling: a point that has switched hold_after times keeps its flag, unless let go.
  now.released = start || !sized(before.released) ? std::vector<char>(n, 0) : before.released;
  now.held.assign(n, 0);
  now.switches.assign(n, 0);
  if (!start && sized(last) && sized(before.switches))
    for (int a = 0; a < n; ++a) {
      if (settings.hold_after > 0 && now.active[a] != last[a] &&
          before.switches[a] >= settings.hold_after && !now.released[a]) {
        now.active[a] = last[a];
        now.held[a] = 1;
      }
      now.switches[a] = before.switches[a] + (now.active[a] != last[a]);
    }
  return now;
}

bool release_held(const ActiveSetMemory& trial, ActiveSetMemory& accepted) {
  bool any = false;
  for (std::size_t a = 0; a < trial.held.size(); ++a)
    if (trial.held[a]) {
      // (the trial's own `released`: the accepted iterate's, or all clear at a solve's start)
      if (accepted.released.size() != trial.released.size())
        accepted.released = trial.released;
      accepted.released[a] = 1;
      any = true;
    }
  return any;
}

} // namespace mortise
