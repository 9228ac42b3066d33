#pragma once
// Shared by the libFuzzer targets (docs/fuzzing.md): bad input must end in a mortise::Error,
// the error every command turns into one line and exit status 1. Any other exception escapes
// the target and libFuzzer reports it (mortise would print "internal error", exit status 2),
// as it reports a crash, a leak, undefined behaviour, a hang (-timeout) or a memory blow-up
// (-rss_limit_mb).

#include "geometry/error.hpp"
#include "geometry/refinement_options.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace mortise::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Small models only: a refinement the fuzzer writes into a file is refused early rather than
/// run (the bound is the same check that guards the CLI, `limit` control points instead of 1e8).
inline void limit_refinement(double limit = 2e4) {
  refinement_limit() = limit;
}

} // namespace mortise::fuzz
