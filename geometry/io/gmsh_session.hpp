#pragma once
// A scoped gmsh session: initializes gmsh quietly on construction and finalizes it on destruction,
// so that every mortise call into gmsh starts from an empty model. Also silences what OpenCASCADE
// prints to standard output while reading or writing CAD files.

#include <string>

namespace mortise {

/// The gmsh library's version (for --version).
std::string gmsh_version();

class GmshSession {
public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

/// While alive, the process's standard output goes to /dev/null.
class QuietStdout {
public:
  QuietStdout();
  ~QuietStdout();
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

private:
  int saved_ = -1;
};

} // namespace mortise
