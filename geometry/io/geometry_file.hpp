#pragma once
// Geometry files by extension: .json (mortise, docs/geometry-format.md) and .xml (G+Smo) read and
// write; .vtu (VTK Bezier cells, with the control net beside it as NAME.net.vtu) write only.

#include "geometry/multipatch.hpp"

#include <string>

namespace mortise {

MultiPatch read_geometry(const std::string& path);
void write_geometry(const MultiPatch& multipatch, const std::string& path);

} // namespace mortise
