#pragma once
// The error a scene text gives (scene files are read relative to the samples).
#include "analysis/io/scene_file.hpp"
#include "core/error.hpp"

#include <string>

namespace mortise::test {

/// The message of the Error that reading `text` as "scene.json" throws, or "(no error)".
inline std::string scene_error(const std::string& text) {
  try {
    parse_scene(text, "scene.json", MORTISE_SAMPLES_DIR);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

} // namespace mortise::test
