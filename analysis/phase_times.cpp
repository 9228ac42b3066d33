#include "analysis/phase_times.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <sstream>
#include <sys/resource.h>
#include <vector>

namespace mortise {
namespace {

PhaseTimes& table() {
  static PhaseTimes times;
  return times;
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The phases open now, innermost last, and when the innermost one last resumed.
struct Running {
  std::vector<Phase> open;
  double wall = 0.0, cpu = 0.0;
};
Running& running() {
  static Running r;
  return r;
}

/// Credits the innermost open phase with the time since it last resumed; restarts the clock.
void credit_innermost() {
  Running& r = running();
  const double wall = wall_seconds(), cpu = process_cpu_seconds();
  if (!r.open.empty()) {
    const int p = static_cast<int>(r.open.back());
    table().wall[p] += wall - r.wall;
    table().cpu[p] += cpu - r.cpu;
  }
  r.wall = wall;
  r.cpu = cpu;
}

} // namespace

const char* phase_name(Phase phase) {
  switch (phase) {
  case Phase::discretize:
    return "discretize";
  case Phase::pattern:
    return "pattern";
  case Phase::bulk_assembly:
    return "bulk assembly";
  case Phase::contact_search:
    return "contact search";
  case Phase::projection:
    return "projection";
  case Phase::contact_assembly:
    return "contact assembly";
  case Phase::symbolic_factorization:
    return "symbolic factorization";
  case Phase::numeric_factorization:
    return "numeric factorization";
  case Phase::solve:
    return "solve";
  case Phase::stress_projection:
    return "stress projection";
  case Phase::output:
    return "output";
  }
  return "?";
}

double PhaseTimes::total_wall() const {
  double sum = 0.0;
  for (const double w : wall)
    sum += w;
  return sum;
}

double PhaseTimes::total_cpu() const {
  double sum = 0.0;
  for (const double c : cpu)
    sum += c;
  return sum;
}

PhaseTimes operator-(const PhaseTimes& a, const PhaseTimes& b) {
  PhaseTimes d;
  for (int p = 0; p < n_phases; ++p) {
    d.wall[p] = a.wall[p] - b.wall[p];
    d.cpu[p] = a.cpu[p] - b.cpu[p];
    d.calls[p] = a.calls[p] - b.calls[p];
  }
  return d;
}

const PhaseTimes& phase_times() {
  return table();
}

void reset_phase_times() {
  table() = PhaseTimes{};
  running() = Running{};
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double peak_resident_mebibytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0; // (Linux: kibibytes)
}

namespace {
std::atomic<int> innermost_phase{-1}; ///< for current_phase(), read by other threads
int unwound_phase = -1;               ///< for phase_left_by_exception()
} // namespace

PhaseTimer::PhaseTimer(Phase phase) : phase_(phase), uncaught_(std::uncaught_exceptions()) {
  credit_innermost(); // pauses the enclosing phase
  running().open.push_back(phase);
  ++table().calls[static_cast<int>(phase)];
  innermost_phase = static_cast<int>(phase);
  unwound_phase = -1;
}

PhaseTimer::~PhaseTimer() {
  if (std::uncaught_exceptions() > uncaught_ && unwound_phase < 0)
    unwound_phase = static_cast<int>(phase_);
  credit_innermost();
  running().open.pop_back(); // the enclosing phase resumes from now
  innermost_phase = running().open.empty() ? -1 : static_cast<int>(running().open.back());
}

const char* current_phase() {
  const int p = innermost_phase;
  return p < 0 ? nullptr : phase_name(static_cast<Phase>(p));
}

const char* phase_left_by_exception() {
  return unwound_phase < 0 ? nullptr : phase_name(static_cast<Phase>(unwound_phase));
}

std::string readable_seconds(double seconds) {
  char text[64];
  if (seconds < 60.0) {
    std::snprintf(text, sizeof text, seconds < 10.0 ? "%.2f s" : "%.1f s", seconds);
  } else {
    const long s = std::lround(seconds);
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  }
  return text;
}

std::string phase_table(const PhaseTimes& times, double total_wall, double total_cpu) {
  std::ostringstream out;
  char line[160];
  std::snprintf(line, sizeof line, "  %-24s %8s %10s %10s %7s\n", "phase", "calls", "wall s",
                "cpu s", "wall %");
  out << line;
  auto row = [&](const char* name, long calls, double wall, double cpu) {
    std::snprintf(line, sizeof line, "  %-24s %8ld %10.3f %10.3f %6.1f%%\n", name, calls, wall, cpu,
                  total_wall > 0 ? 100.0 * wall / total_wall : 0.0);
    out << line;
  };
  for (int p = 0; p < n_phases; ++p)
    if (times.calls[p] > 0)
      row(phase_name(static_cast<Phase>(p)), times.calls[p], times.wall[p], times.cpu[p]);
  row("other", 0, std::max(0.0, total_wall - times.total_wall()),
      std::max(0.0, total_cpu - times.total_cpu()));
  std::snprintf(line, sizeof line, "  %-24s %8s %10.3f %10.3f\n", "total", "", total_wall,
                total_cpu);
  out << line;
  std::snprintf(line, sizeof line, "  peak resident memory %.0f MiB\n", peak_resident_mebibytes());
  out << line;
  return out.str();
}

} // namespace mortise
