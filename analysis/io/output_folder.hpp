#pragma once
// The output folder of an analysis run, owned by the run (docs/output-folder.md):
//   - a lock, `.mortise.lock` (flock, released however the process ends, SIGKILL included):
//     a second run into the folder is refused at once, naming the holder, or waits for it;
//   - `manifest.txt`, mortise's own (its first line says so): every name is added to it before
//     the file is first written, so that the next run knows every file a killed run left; the
//     next run removes the listed files, and only those;
//   - a folder that holds files but no manifest of mortise's is refused (it is not mortise's);
//   - temporaries (NAME.tmp-PID, NAME.tmp-PID.EXT) that a killed run left are removed;
//   - the previous run's files stay until this run has its first result (release_previous);
//   - a reserve of disk space (`.mortise.reserve`, 256 KiB), given up to write the run's
//     status when the disk is full.

#include <set>
#include <string>

namespace mortise {

class OutputFolder {
public:
  /// Creates `directory` if needed and takes its lock: waits for a run that holds it if `wait`,
  /// else throws naming the holder (its pid and command). `command` is this run's, for the lock
  /// and the manifest. Throws if the folder holds entries but no manifest of mortise's.
  OutputFolder(std::string directory, const std::string& command, bool wait);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& directory() const { return directory_; }
  std::string path(const std::string& name) const { return directory_ + "/" + name; }

  /// Adds `name` (a plain file name) to the manifest before it is first written.
  void claim(const std::string& name);
  /// The names this run has claimed, in order of their names.
  const std::set<std::string>& claimed() const { return claimed_; }
  /// Removes the previous run's files that this run has not claimed (at its first result).
  void release_previous();
  /// Rewrites the manifest whole: the names claimed and the previous run's not yet released.
  void write_manifest();
  /// Gives the reserve back to the file system (before the status is written on a full disk);
  /// whether there was one.
  bool free_reserve();

  /// The first line of mortise's manifest.
  static constexpr const char* manifest_signature = "# mortise manifest 1";

private:
  void append_to_manifest(const std::string& name);

  std::string directory_;
  int lock_ = -1;
  std::set<std::string> claimed_;
  std::set<std::string> previous_; ///< listed by the previous run's manifest, not yet removed
};

/// Whether `name` is a temporary that mortise's atomic writes make (NAME.tmp-PID[.EXT]).
bool is_temporary_name(const std::string& name);

} // namespace mortise
