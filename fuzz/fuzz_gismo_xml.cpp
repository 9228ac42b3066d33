// The G+Smo XML reader with the repairs every read makes, and the writer on what it read.
#include "fuzz/fuzz_common.hpp"
#include "geometry/io/gismo_xml.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mortise::fuzz::limit_refinement();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return mortise::fuzz::read_geometry(data, size, "fuzz.xml", mortise::parse_gismo_xml,
                                      mortise::gismo_xml);
}
