#pragma once
// mortise's native geometry format (JSON), documented in docs/geometry-format.md.
// Numbers are written in the shortest form that reads back to the same double: round trips are
// exact.

#include "geometry/multipatch.hpp"

#include <string>

namespace mortise {

/// Parses the text of a geometry file; `source` (the file name) prefixes every error message,
/// followed by the JSON path of the offending entry, e.g. "shell.json: patches[0].weights[3]: ...".
MultiPatch parse_geometry_json(const std::string& text, const std::string& source);
MultiPatch read_geometry_json(const std::string& path);

std::string geometry_to_json(const MultiPatch& multipatch);
void write_geometry_json(const MultiPatch& multipatch, const std::string& path);

} // namespace mortise
