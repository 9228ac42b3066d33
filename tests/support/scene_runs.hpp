#pragma once
// Sample scenes run in-process (run_scene), as `mortise analyze -q` would run them.
#include "cli/run_scene.hpp"
#include "core/error.hpp"
#include "support/command.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mortise::test {

/// The sample scene MORTISE_SAMPLES_DIR/name, its geometry paths made absolute and its
/// "output" entry replaced by `output`.
inline nlohmann::json sample_scene(const std::string& name, const nlohmann::json& output) {
  const std::filesystem::path file = std::filesystem::path(MORTISE_SAMPLES_DIR) / name;
  std::ifstream in(file);
  nlohmann::json scene = nlohmann::json::parse(in);
  for (nlohmann::json& body : scene["bodies"])
    if (body["geometry"].is_string())
      body["geometry"] = (file.parent_path() / body["geometry"].get<std::string>()).string();
  scene["output"] = output;
  return scene;
}

/// Writes `scene` to dir/name.json and runs it with its outputs in dir/name; returns the exit
/// status and what the run printed with its error line (a scene refused before the run: 1 and
/// the error).
inline CommandResult run_scene_in(const std::filesystem::path& dir, const nlohmann::json& scene,
                                  const std::string& name) {
  const std::filesystem::path file = dir / (name + ".json");
  std::ofstream(file) << scene.dump(1);
  RunOptions options;
  options.scene = file.string();
  options.output = (dir / name).string();
  options.verbosity = Verbosity::quiet;
  std::ostringstream out;
  try {
    const RunSummary summary = run_scene(options, out);
    return {summary.exit_status, out.str() + summary.message};
  } catch (const Error& e) {
    return {1, out.str() + e.what()};
  }
}

} // namespace mortise::test
