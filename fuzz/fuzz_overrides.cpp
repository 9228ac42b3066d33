// The options and scene keys that size a model: each line of the input is a `--set` override
// (PATH=VALUE), applied to the stretch sample's scene and read as `analyze --check` reads it
// (the refinement, the discretization), or a refinement option ("--h SPEC", "--grade SPEC",
// "--elevate SPEC", "--insert SPEC"), parsed and applied to a box as `mortise refine` does.
#include "analysis/io/scene_file.hpp"
#include "contact/io/contact_scene.hpp"
#include "fuzz/fuzz_common.hpp"
#include "geometry/constructors.hpp"
#include "geometry/io/file_utilities.hpp"

#include <sstream>
#include <vector>

namespace {
std::string stretch_scene;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mortise::fuzz::limit_refinement(1000);
  stretch_scene = mortise::read_text_file(MORTISE_SAMPLES_DIR "/stretch/stretch.json");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mortise;
  std::istringstream lines(fuzz::text(data, size));
  std::vector<std::string> overrides, elevate, split, insert, grade;
  for (std::string line; std::getline(lines, line);) {
    const std::size_t space = line.find(' ');
    const std::string option = line.substr(0, space);
    const std::string spec = space == std::string::npos ? "" : line.substr(space + 1);
    if (option == "--elevate")
      elevate.push_back(spec);
    else if (option == "--h")
      split.push_back(spec);
    else if (option == "--insert")
      insert.push_back(spec);
    else if (option == "--grade")
      grade.push_back(spec);
    else
      overrides.push_back(line);
  }
  try {
    const RefinementOptions options =
        parse_refinement_options(elevate, split, insert, grade, "elevate-first");
    (void)apply_refinement(box({0.0, 0.0, 0.0}, {1.0, 2.0, 3.0}), options);
  } catch (const Error&) {
  }
  try {
    const std::string text = apply_overrides(stretch_scene, "stretch.json", overrides);
    const Scene scene = parse_scene(text, "stretch.json", MORTISE_SAMPLES_DIR "/stretch");
    (void)read_contact(scene);
  } catch (const Error&) {
  }
  return 0;
}
