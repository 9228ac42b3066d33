#pragma once
// What the nonlinear solvers report and share: the iteration monitor they print to, the records
// of their iterations and steps, and the converged state of the equilibrium path.

#include "analysis/phase_times.hpp"

#include <Eigen/Core>

#include <any>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace mortise {

enum class Verbosity { quiet, normal, verbose };

struct IterationRecord {
  double residual = 0.0;
  double energy = 0.0;
  double step_length = 1.0; ///< the line search's factor of the update that led here
};

struct StepRecord {
  int step = 0;      ///< 1-based index of the nominal step
  double time = 0.0; ///< pseudo-time reached
  bool converged = false;
  int cutbacks = 0;
  std::vector<IterationRecord> iterations; ///< of the final, successful attempt
  /// From run(): the Newton iterations of every converged solve of the step, in order (one
  /// entry, that of `iterations`, unless the step was cut back into several increments; a failed
  /// step: those of its increments that converged before it failed).
  std::vector<int> substep_iterations;
  std::string failure; ///< why the last attempt failed, if it did
  bool fatal = false;  ///< a failure that a smaller step cannot mend (a singular first tangent)
  bool interrupted = false; ///< stopped on request (set_stop_request) before it converged
  /// The negative eigenvalues of the tangent where the attempt started, beyond one per unknown
  /// of the contributions (a stable saddle point of displacements and contact multipliers has
  /// exactly that many: the second-order condition of a constrained minimum); > 0: the state it
  /// started from is an unstable equilibrium. -1 where the linear solver does not count them.
  int unstable_directions = -1;
  /// From run(): the increments along the path by continuation past a fold in the step (their
  /// Newton iterations are among substep_iterations).
  int arc_increments = 0;
  /// From run(): the damped updates of the relaxations in the step (NewtonSettings::
  /// max_relaxation_iterations), not among substep_iterations.
  int relaxation_iterations = 0;
  double seconds = 0.0;
  PhaseTimes times; ///< spent in each phase by the step (its failed attempts too), from run()
};

/// Where the solvers report: at Verbosity::normal a line per Newton iteration to `log`, at
/// verbose also the line search's trials and the continuation's corrections. `stop_requested`,
/// if set, is asked before every iteration: true stops the solve unconverged (`interrupted`).
struct IterationMonitor {
  std::ostream& log;
  Verbosity verbosity = Verbosity::normal;
  std::function<bool()> stop_requested;
  bool shows(Verbosity level) const { return verbosity >= level; }
  bool stop() const { return stop_requested && stop_requested(); }
};

/// The last converged state of the equilibrium path and the one before it (the extrapolating
/// predictor's and the continuation's secant), with the reactions and prescribed flags there
/// and the problem's committed history.
struct PathState {
  Eigen::VectorXd x;
  double t = 0.0;
  Eigen::VectorXd x_before;
  double t_before = -1.0; ///< < 0: no state before x
  Eigen::VectorXd out_of_balance;
  std::vector<char> constrained;
  std::any history;
  bool has_secant() const { return t_before >= 0 && t > t_before && x_before.size() == x.size(); }
};

/// "1.234e-05"
std::string scientific(double value);

} // namespace mortise
