// mortise's JSON geometry reader (docs/geometry-format.md) with the repairs every read makes,
// and what `info` computes of a model.
#include "fuzz/fuzz_common.hpp"
#include "geometry/io/json_geometry.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mortise::fuzz::limit_refinement();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return mortise::fuzz::read_geometry(data, size, "fuzz.json", mortise::parse_geometry_json,
                                      mortise::geometry_to_json);
}
