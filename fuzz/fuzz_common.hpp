#pragma once
// Shared by the libFuzzer targets (docs/fuzzing.md): bad input must end in a mortise::Error,
// the error every command turns into one line and exit status 1. Any other exception escapes
// the target and libFuzzer reports it (mortise would print "internal error", exit status 2),
// as it reports a crash, a leak, undefined behaviour, a hang (-timeout) or a memory blow-up
// (-rss_limit_mb).

#include "core/error.hpp"
#include "geometry/io/geometry_file.hpp"
#include "geometry/quadrature.hpp"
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

/// A geometry reader's target: `parse` (text, file name) on the input, then what every read does
/// with a model (the repairs), what `info` computes of it (the measures of each patch) and
/// `write` (the writer of the same format) on it. A mortise::Error anywhere ends the input.
template <class Parse, class Write>
int read_geometry(const std::uint8_t* data, std::size_t size, const char* name, Parse parse,
                  Write write) {
  try {
    MultiPatch model = parse(text(data, size), name);
    repair_geometry(model, name);
    for (const NurbsPatch& patch : model.patches)
      (void)measure(patch, 3);
    (void)write(model);
  } catch (const Error&) {
  }
  return 0;
}

} // namespace mortise::fuzz
