#pragma once
// Reading scene files (JSON, docs/scene-format.md). Every entry is validated: an unknown key, a
// wrong type, a face that does not exist, a negative Young's modulus, each gets one error naming
// the file and the JSON path ("hertz.json: bodies[0].material.E: ...").

#include "analysis/scene.hpp"

#include <string>
#include <vector>

namespace mortise {

Scene read_scene(const std::string& path);

/// The scene text with each override "PATH=VALUE" applied (`analyze --set`). PATH names a member
/// of the scene by keys and indices: `steps`, `contact[0].eps_N`, `bodies[1].material.E`; its
/// last key may be new, every other part must exist. VALUE is JSON (a number, true, an array, a
/// quoted string), or else taken as a string. Throws mortise::Error naming the override and
/// where its path leaves the scene.
std::string apply_overrides(const std::string& text, const std::string& source,
                            const std::vector<std::string>& overrides);
/// From text; geometry files are looked up relative to `directory`.
Scene parse_scene(const std::string& text, const std::string& source, const std::string& directory);

} // namespace mortise
