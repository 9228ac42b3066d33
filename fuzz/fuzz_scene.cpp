// The scene reader (docs/scene-format.md) with its contact section, as `analyze --check` runs
// it: JSON, bodies and their geometry files (samples/geometry, relative to samples/hertz), the
// refinement, the discretization, conditions, loads and contact pairs.
#include "analysis/io/scene_file.hpp"
#include "contact/io/contact_scene.hpp"
#include "fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // 1000 control points: the stretch and Lame samples are discretized, the paper-size scenes
  // stop at the check (a discretization of theirs takes seconds under the sanitizers)
  mortise::fuzz::limit_refinement(1000);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mortise;
  try {
    const Scene scene =
        parse_scene(fuzz::text(data, size), "fuzz.json", MORTISE_SAMPLES_DIR "/hertz");
    (void)read_contact(scene);
  } catch (const Error&) {
  }
  return 0;
}
