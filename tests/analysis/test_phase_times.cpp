#include "analysis/phase_times.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace mortise {
namespace {

void busy_for(double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  volatile double x = 0.0;
  while (std::chrono::steady_clock::now() < end)
    x = x + 1.0;
}

TEST(PhaseTimes, ANestedPhasePausesItsParentSoTheTimesAreExclusive) {
  reset_phase_times();
  const auto start = std::chrono::steady_clock::now();
  {
    const PhaseTimer outer(Phase::bulk_assembly);
    busy_for(0.02);
    {
      const PhaseTimer inner(Phase::solve);
      std::this_thread::sleep_for(std::chrono::milliseconds(30)); // (at least 30 ms)
    }
    busy_for(0.02);
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const PhaseTimes& t = phase_times();
  EXPECT_EQ(t.calls[static_cast<int>(Phase::bulk_assembly)], 1);
  EXPECT_EQ(t.calls[static_cast<int>(Phase::solve)], 1);
  EXPECT_EQ(t.calls[static_cast<int>(Phase::output)], 0);
  // Exclusive: the two together fit in the elapsed time (were the outer one to hold the inner
  // one too, they would exceed it by the inner one's 30 ms), and each has at least its own time.
  EXPECT_LE(t.total_wall(), elapsed);
  EXPECT_GE(t.wall_of(Phase::solve), 0.030);
  EXPECT_GE(t.wall_of(Phase::bulk_assembly), 0.040);
  EXPECT_LT(t.wall_of(Phase::bulk_assembly), elapsed - 0.030 + 1e-9);
  // The busy phase is credited with CPU time. (Nothing is asserted of the sleeping one: the CPU
  // time is the whole process's, and a library's own threads may run meanwhile.)
  EXPECT_GT(t.cpu[static_cast<int>(Phase::bulk_assembly)], 0.0);
}

TEST(PhaseTimes, ADifferenceIsWhatHappenedBetweenTwoReadings) {
  reset_phase_times();
  { const PhaseTimer timer(Phase::output); }
  const PhaseTimes before = phase_times();
  {
    const PhaseTimer timer(Phase::output);
    busy_for(0.005);
  }
  const PhaseTimes step = phase_times() - before;
  EXPECT_EQ(step.calls[static_cast<int>(Phase::output)], 1);
  EXPECT_GE(step.wall_of(Phase::output), 0.005);
  EXPECT_NEAR(step.wall_of(Phase::output) + before.wall_of(Phase::output),
              phase_times().wall_of(Phase::output), 1e-12);
}

TEST(PhaseTimes, TheTableNamesEveryTimedPhaseTheRestAndThePeakMemory) {
  reset_phase_times();
  { const PhaseTimer timer(Phase::numeric_factorization); }
  const std::string table = phase_table(phase_times(), 1.0, 1.0);
  EXPECT_NE(table.find("numeric factorization"), std::string::npos);
  EXPECT_EQ(table.find("symbolic factorization"), std::string::npos); // never called
  EXPECT_NE(table.find("other"), std::string::npos);
  EXPECT_NE(table.find("peak resident memory"), std::string::npos);
  EXPECT_GT(peak_resident_mebibytes(), 1.0);
}

TEST(PhaseTimes, DurationsPastAMinuteReadAsHoursMinutesSeconds) {
  EXPECT_EQ(readable_seconds(0.4234), "0.42 s");
  EXPECT_EQ(readable_seconds(12.34), "12.3 s");
  EXPECT_EQ(readable_seconds(75.2), "0:01:15");
  EXPECT_EQ(readable_seconds(3725.0), "1:02:05");
  EXPECT_EQ(readable_seconds(1440.0), "0:24:00");
}

} // namespace
} // namespace mortise
