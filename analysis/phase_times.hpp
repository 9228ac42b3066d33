#pragma once
// Wall and CPU seconds per phase of a run (discretize, pattern, assembly, contact, factorization,
// solve, output), one table per process, like MOOSE's PerfGraph or FEBio's timing summary. A
// phase is timed by a scope (PhaseTimer) on the thread that runs the analysis, outside OpenMP
// regions; a phase started inside another pauses it, so the times are exclusive and add up to
// the time spent in timed phases. CPU seconds are those of the whole process (all threads).

#include <array>
#include <string>

namespace mortise {

enum class Phase {
  discretize,       ///< reading the geometry and the scene, refinement, elements and quadrature
  pattern,          ///< the sparse pattern of the bulk tangent
  bulk_assembly,    ///< element residuals and tangents, their scatter
  contact_search,   ///< the master's configuration: its boxes and extraction
  projection,       ///< closest point projections of the slave Gauss points
  contact_assembly, ///< the contact residual and tangent, merged into the system's
  symbolic_factorization,
  numeric_factorization,
  solve,             ///< forward and back substitution
  stress_projection, ///< stresses and strains at the nodes for output
  output             ///< writing files
};
inline constexpr int n_phases = 11;

const char* phase_name(Phase phase);

struct PhaseTimes {
  std::array<double, n_phases> wall{}, cpu{};
  std::array<long, n_phases> calls{};
  double wall_of(Phase p) const { return wall[static_cast<int>(p)]; }
  double total_wall() const;
  double total_cpu() const;
};
PhaseTimes operator-(const PhaseTimes& a, const PhaseTimes& b);

/// What the process has spent in each phase so far.
const PhaseTimes& phase_times();
/// Forgets every time (a test's fresh start); not while a PhaseTimer is alive.
void reset_phase_times();

/// Seconds of CPU of the whole process (every thread) and the peak resident memory in MiB.
double process_cpu_seconds();
double peak_resident_mebibytes();

/// Times its scope as `phase`.
class PhaseTimer {
public:
  explicit PhaseTimer(Phase phase);
  ~PhaseTimer();
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

private:
  Phase phase_;
  int uncaught_; ///< std::uncaught_exceptions() at the start: more at the end is an unwinding
};

/// The name of the phase being timed now (the innermost PhaseTimer), or nullptr; safe to call
/// from another thread (a progress display).
const char* current_phase();

/// The innermost phase that the last exception left (its PhaseTimer the first to be unwound),
/// or nullptr if none since a phase last started: where a caught std::bad_alloc happened.
const char* phase_left_by_exception();

/// The table printed at the end of a run: per phase its calls, wall and CPU seconds and share of
/// the wall time `total_wall` (the rest is "other"), then the peak memory.
std::string phase_table(const PhaseTimes& times, double total_wall, double total_cpu);

/// A duration as people read it: "0.42 s", "12.3 s", "1:02:03" past a minute.
std::string readable_seconds(double seconds);

} // namespace mortise
