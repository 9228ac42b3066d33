#pragma once
// What a run prints, kept: `analyze` copies its standard output and standard error into
// OUT/mortise.log (after a header: the command, the start time, the versions and threads), with
// every Newton iteration even where the terminal shows only a step's summary. On a terminal the
// iterations of the step being solved show as one live line instead.

#include <iosfwd>
#include <memory>
#include <string>

namespace mortise {

class RunLog {
public:
  /// Starts copying std::cout and std::cerr into `path`, after `header`. Throws mortise::Error if
  /// the file cannot be created.
  RunLog(const std::string& path, const std::string& header);
  ~RunLog(); ///< restores std::cout and std::cerr
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  /// A stream for the Newton iterations: each line goes to the log file and, if `live` (standard
  /// output is a terminal), replaces the live line on the terminal.
  std::ostream& iterations(bool live);
  /// Clears the live line (before a step's summary is printed).
  void end_live_line();

private:
  struct Buffers;
  std::unique_ptr<Buffers> buffers_;
};

/// Whether standard output is a terminal.
bool stdout_is_terminal();

/// The live line in at most `width` columns (0: no limit), made of whole fields only (the runs
/// of `step` and `iteration` between two spaces; a number is never cut): the step's fields, the
/// iteration's number and residual, `phase`, then the iteration's other fields in order as they
/// fit, and `time` at the end.
std::string fit_live_line(const std::string& step, const std::string& iteration,
                          const std::string& phase, const std::string& time, std::size_t width);

} // namespace mortise
