// The active-set rules of a contact pair (active_set_policy.hpp) on a handful of control points:
// (41) itself, the starting contact, the growth and release limits, open supports and
// anti-cycling, each against the values its rule gives.
#include "contact/active_set_policy.hpp"

#include <gtest/gtest.h>

using namespace mortise;

namespace {

/// A trial of n points, every support projected and open (g_N > 0) unless changed.
ActiveSetTrial trial(std::initializer_list<double> lambda_hat) {
  const int n = static_cast<int>(lambda_hat.size());
  ActiveSetTrial t{Eigen::VectorXd(n), Eigen::VectorXd::Ones(n), Eigen::VectorXd::Constant(n, 0.1),
                   Eigen::VectorXd::Constant(n, 0.1)};
  int a = 0;
  for (const double l : lambda_hat)
    t.lambda_hat[a++] = l;
  return t;
}

std::vector<char> flags(std::initializer_list<int> values) {
  return std::vector<char>(values.begin(), values.end());
}

} // namespace

TEST(ActiveSetPolicy, FollowsConditionFortyOneWhereNoRuleApplies) {
  ActiveSetSettings off;
  off.growth_limit = off.release_limit = 0.0;
  off.hold_after = 0;
  ActiveSetTrial t = trial({-1.0, 0.0, 2.0, -3.0});
  t.projected_area[3] = 0.0; // (nothing of its support projects)
  EXPECT_EQ(choose_active_set(off, t, {}, true).active, flags({1, 1, 0, 0}));
  t.strict = true; // (penalty: lambda_hat < 0)
  EXPECT_EQ(choose_active_set(off, t, {}, true).active, flags({1, 0, 0, 0}));
}

TEST(ActiveSetPolicy, StartsContactWithinTheInitialGapOnlyAtASolvesStartWithNothingActive) {
  ActiveSetSettings settings;
  settings.initial_gap = 0.2;
  ActiveSetTrial t = trial({1.0, 1.0, 1.0});
  t.weighted_gap[2] = t.nearest[2] = 0.5;
  EXPECT_EQ(choose_active_set(settings, t, {}, true).active, flags({1, 1, 0}));
  const ActiveSetMemory first = choose_active_set(settings, t, {}, true);
  EXPECT_EQ(choose_active_set(settings, t, first, false).active, flags({0, 0, 0}))
      << "only the first trial";
}

TEST(ActiveSetPolicy, EstablishingContactTakesTheDeepestNewPointsFirst) {
  // A cold start (nothing active), then (41) switches on four points: only those with
  // lambda_hat <= 0.7 of the deepest (-10) are taken; the next trial offers the others again.
  ActiveSetSettings settings;
  const ActiveSetMemory cold = choose_active_set(settings, trial({1, 1, 1, 1, 1}), {}, true);
  ASSERT_TRUE(cold.establishing);
  const ActiveSetMemory next =
      choose_active_set(settings, trial({-10, -5, -8, -7, 1}), cold, false);
  EXPECT_EQ(next.active, flags({1, 0, 1, 1, 0}));
  EXPECT_EQ(choose_active_set(settings, trial({-10, -5, -8, -7, 1}), next, false).active,
            flags({1, 1, 1, 1, 0}));
  // A solve that starts in contact obeys (41) at once.
  const ActiveSetMemory warm = choose_active_set(settings, trial({-1, 1, 1, 1, 1}), {}, true);
  EXPECT_FALSE(warm.establishing);
  EXPECT_EQ(choose_active_set(settings, trial({-10, -5, -8, -7, 1}), warm, false).active,
            flags({1, 1, 1, 1, 0}));
}

TEST(ActiveSetPolicy, EstablishingContactLetsGoOfTheMostTensilePointsFirst) {
  ActiveSetSettings settings;
  settings.growth_limit = 0.0;
  const ActiveSetMemory cold = choose_active_set(settings, trial({1, 1, 1}), {}, true);
  const ActiveSetMemory closed = choose_active_set(settings, trial({-1, -1, -1}), cold, false);
  ASSERT_EQ(closed.active, flags({1, 1, 1}));
  EXPECT_EQ(choose_active_set(settings, trial({100, 10, 80}), closed, false).active,
            flags({0, 1, 0}));
}

TEST(ActiveSetPolicy, AnOpenSupportIsInactiveUntilTouchedAndStaysTouchedInTheSolve) {
  ActiveSetSettings settings;
  settings.open_support = true;
  ActiveSetTrial t = trial({-1.0, -1.0});
  t.nearest[1] = -0.01; // (a Gauss point of its support closed)
  const ActiveSetMemory first = choose_active_set(settings, t, {}, true);
  EXPECT_EQ(first.active, flags({0, 1}));
  t.nearest[1] = 0.05; // open again: still touched in this solve
  EXPECT_EQ(choose_active_set(settings, t, first, false).active, flags({0, 1}));
  EXPECT_EQ(choose_active_set(settings, t, first, true).active, flags({0, 0})) << "a new solve";
}

TEST(ActiveSetPolicy, APointThatSwitchedTwiceIsHeldUntilReleased) {
  ActiveSetSettings settings;
  settings.growth_limit = settings.release_limit = 0.0;
  ActiveSetMemory m = choose_active_set(settings, trial({-1}), {}, true);
  m = choose_active_set(settings, trial({1}), m, false);  // switch 1
  m = choose_active_set(settings, trial({-1}), m, false); // switch 2
  ASSERT_EQ(m.switches, std::vector<int>{2});
  ActiveSetMemory held = choose_active_set(settings, trial({1}), m, false);
  EXPECT_EQ(held.active, flags({1}));
  EXPECT_EQ(held.held, flags({1}));
  ActiveSetMemory accepted = m; // (the iterate the held trial continued)
  EXPECT_TRUE(release_held(held, accepted));
  const ActiveSetMemory again = choose_active_set(settings, trial({1}), accepted, false);
  EXPECT_EQ(again.active, flags({0})) << "let go: (41) again";
  EXPECT_EQ(again.held, flags({0}));
  EXPECT_FALSE(release_held(again, accepted));
}
