#pragma once
// Reading scene files (JSON, docs/scene-format.md). Every entry is validated: an unknown key, a
// wrong type, a face that does not exist, a negative Young's modulus, each gets one error naming
// the file and the JSON path ("hertz.json: bodies[0].material.E: ...").

#include "analysis/scene.hpp"

#include <string>

namespace mortise {

Scene read_scene(const std::string& path);
/// From text; geometry files are looked up relative to `directory`.
Scene parse_scene(const std::string& text, const std::string& source, const std::string& directory);

} // namespace mortise
