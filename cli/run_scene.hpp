#pragma once
// One analysis run as a library call: read a scene file (with --set overrides), discretize its
// bodies, add its contact pairs, solve its steps and write its results (analysis/io/results.hpp,
// contact/io/contact_results.hpp) into an output folder, printing the run's lines to `out` and
// copying them, with every Newton iteration, into OUT/mortise.log. `mortise analyze` is a thin
// wrapper around it; the sample tests call it in-process.

#include "analysis/boundary_conditions.hpp"
#include "analysis/solve_records.hpp"
#include "contact/mortar_contact.hpp"

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace mortise {

struct RunOptions {
  std::string scene;                  ///< the scene file
  std::string output;                 ///< the output folder (empty: out/ and the scene's stem)
  std::vector<std::string> overrides; ///< PATH=VALUE changes of the scene before it is read
  Verbosity verbosity = Verbosity::normal;
  bool check = false;     ///< read and discretize, print what would run, solve nothing
  bool live_line = false; ///< the Newton iterations on one live terminal line
  std::function<bool()> stop_requested; ///< asked before every iteration (a signal's flag)
  bool wait = false; ///< wait for another run that holds the output folder (else refused)
  /// The exit status of an interruption by stop_requested (128 + the signal's number).
  std::function<int()> interrupt_status = [] { return 130; };
};

/// What a run did, beside the files it wrote.
struct RunSummary {
  /// 0: every step converged (or --check); 1: a step failed or an output could not be written
  /// (`message` says which and why, and it is in OUT/mortise.log); interrupt_status():
  /// interrupted.
  int exit_status = 0;
  std::string message;
  std::string directory;
  std::vector<StepRecord> steps; ///< the converged steps, in order
  StepRecord last;               ///< the last step's record (the failed one, if one failed)
  int linear_solves = 0;
  double seconds = 0.0;
  /// Per reaction group of the scene, in its order: the name and the reaction at the end.
  std::vector<std::pair<std::string, Reaction>> reactions;
  /// Per contact pair at the end: its name and state.
  std::vector<std::pair<std::string, ContactState>> contact;
  /// The global balance at the end: supports + loads + rigid masters' contact, and the forces'
  /// gross magnitude.
  Eigen::Vector3d imbalance = Eigen::Vector3d::Zero();
  double gross_force = 0.0;
};

/// Runs a scene; throws mortise::Error where the scene cannot be read or its output folder not
/// taken (before anything is solved: analysis/io/output_folder.hpp). Running out of memory is a
/// failed run (exit status 1, the phase it happened in named) like any other.
RunSummary run_scene(const RunOptions& options, std::ostream& out);

} // namespace mortise
