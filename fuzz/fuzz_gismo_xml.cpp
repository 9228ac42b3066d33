// The G+Smo XML reader with the repairs every read makes, and the writer on what it read.
#include "fuzz/fuzz_common.hpp"
#include "geometry/io/geometry_file.hpp"
#include "geometry/io/gismo_xml.hpp"
#include "geometry/quadrature.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mortise::fuzz::limit_refinement();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mortise;
  try {
    MultiPatch model = parse_gismo_xml(fuzz::text(data, size), "fuzz.xml");
    repair_geometry(model, "fuzz.xml");
    for (const NurbsPatch& patch : model.patches)
      (void)measure(patch, 3);
    (void)gismo_xml(model);
  } catch (const Error&) {
  }
  return 0;
}
