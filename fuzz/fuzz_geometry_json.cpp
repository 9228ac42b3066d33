// mortise's JSON geometry reader (docs/geometry-format.md) with the repairs every read makes,
// and what `info` computes of a model.
#include "fuzz/fuzz_common.hpp"
#include "geometry/io/geometry_file.hpp"
#include "geometry/io/json_geometry.hpp"
#include "geometry/quadrature.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mortise::fuzz::limit_refinement();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mortise;
  try {
    MultiPatch model = parse_geometry_json(fuzz::text(data, size), "fuzz.json");
    repair_geometry(model, "fuzz.json");
    for (const NurbsPatch& patch : model.patches)
      (void)measure(patch, 3);
    (void)geometry_to_json(model);
  } catch (const Error&) {
  }
  return 0;
}
