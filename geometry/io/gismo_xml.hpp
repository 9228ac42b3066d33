#pragma once
// G+Smo XML geometry files (gismo/gismo: gsXml): BSpline, Nurbs, TensorBSpline2/3,
// TensorNurbs2/3 and a MultiPatch with interfaces and boundaries.
//
// Reading: without a <MultiPatch>, every <Geometry> becomes a patch, in document order. Patch
// numbers in <interfaces> and <boundary> are Geometry ids. An unnamed <boundary> that lists exactly
// the sides in no interface is implied by the topology and not stored; any other unnamed one is
// stored as the named boundary "boundary", and <boundary name="..."> as that name.
// Writing: 17 significant digits (exact round trip); the unnamed <boundary> lists the free sides
// (or the set named "boundary" if the model has one), named sets follow as <boundary name=...>.

#include "geometry/multipatch.hpp"

#include <string>

namespace mortise {

MultiPatch parse_gismo_xml(const std::string& text, const std::string& source);
MultiPatch read_gismo_xml(const std::string& path);

std::string gismo_xml(const MultiPatch& multipatch);
void write_gismo_xml(const MultiPatch& multipatch, const std::string& path);

/// The XML library's name and version (for --version).
std::string xml_library_version();

} // namespace mortise
