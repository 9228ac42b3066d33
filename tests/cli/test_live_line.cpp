// The live line of a run on a terminal (cli/run_log.hpp): whole fields that fit the width, the
// most useful first, never a number cut.
#include "cli/run_log.hpp"

#include <gtest/gtest.h>

namespace {

const std::string step = "step 3/12  t = 0.25";
const std::string iteration = "iteration  2  |r| = 4.036e-11  |r|/|r0| = 5.839e-02  "
                              "block-slab: 84 active (+6 -3)  [0.206 s: assembly 0.107, "
                              "factorization 0.091, solve 0.002]";
const std::string phase = "(numeric factorization)";
const std::string clock_field = "[12.3 s, about 1:02:03 left]";

} // namespace

TEST(LiveLine, WithoutALimitEveryFieldShows) {
  EXPECT_EQ(mortise::fit_live_line(step, iteration, phase, clock_field, 0),
            "step 3/12  t = 0.25  iteration 2  |r| = 4.036e-11  |r|/|r0| = 5.839e-02  "
            "block-slab: 84 active (+6 -3)  [0.206 s: assembly 0.107, factorization 0.091, "
            "solve 0.002]  (numeric factorization)  [12.3 s, about 1:02:03 left]");
}

TEST(LiveLine, AtEveryWidthOnlyWholeFieldsShowAndTheResidualFirst) {
  for (std::size_t width = 40; width <= 240; ++width) {
    const std::string line = mortise::fit_live_line(step, iteration, phase, clock_field, width);
    EXPECT_LE(line.size(), width);
    EXPECT_TRUE(line.ends_with(clock_field)) << line;
    // a residual shows whole or not at all
    if (line.find("|r| =") != std::string::npos) {
      EXPECT_NE(line.find("|r| = 4.036e-11"), std::string::npos) << line;
    }
    if (width >= 80) { // the step, the iteration and its residual fit in 80 columns
      EXPECT_NE(line.find("step 3/12  t = 0.25  iteration 2  |r| = 4.036e-11"), std::string::npos)
          << width << ": " << line;
    }
    if (width >= 110) { // then the phase, before the iteration's other fields
      EXPECT_NE(line.find(phase), std::string::npos) << width << ": " << line;
    }
  }
}

TEST(LiveLine, ANarrowTerminalStillShowsTheTime) {
  EXPECT_EQ(mortise::fit_live_line(step, iteration, phase, clock_field, 30), clock_field);
  EXPECT_EQ(mortise::fit_live_line(step, iteration, phase, clock_field, 10),
            clock_field.substr(0, 10));
}
