#pragma once
// `mortise --version`, also at the head of a run's log.

#include <string>

namespace mortise {

/// mortise's version, the libraries it was built with and the threads it would use.
std::string version_text();

} // namespace mortise
