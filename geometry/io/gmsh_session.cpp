#include "geometry/io/gmsh_session.hpp"

#include <gmsh.h>

#include <cstdio>
#include <fcntl.h>
#include <unistd.h>

namespace mortise {

std::string gmsh_version() {
  return GMSH_API_VERSION;
}

GmshSession::GmshSession() {
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 1);
}

GmshSession::~GmshSession() {
  gmsh::finalize();
}

QuietStdout::QuietStdout() {
  std::fflush(stdout);
  saved_ = ::dup(STDOUT_FILENO);
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::close(null);
  }
}

QuietStdout::~QuietStdout() {
  std::fflush(stdout);
  if (saved_ >= 0) {
    ::dup2(saved_, STDOUT_FILENO);
    ::close(saved_);
  }
}

} // namespace mortise
