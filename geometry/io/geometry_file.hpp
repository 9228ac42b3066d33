#pragma once
// Geometry files by extension: .json (mortise, docs/geometry-format.md) and .xml (G+Smo) read and
// write; .vtu (VTK Bezier cells, with the control net beside it as NAME.net.vtu) write only.

#include "geometry/multipatch.hpp"

#include <string>
#include <vector>

namespace mortise {

/// Reads a geometry file and repairs what would make a wrong model: a left-handed volume patch
/// is reversed in w (reorient_left_handed), and sides that coincide but are in no interface (the
/// seam of a patch closed on itself, or two patches that meet) are tied (detect_interfaces).
/// Each repair is said in `notes`, one line each, naming the file.
MultiPatch read_geometry(const std::string& path, std::vector<std::string>* notes = nullptr);
/// The repairs of read_geometry on a model read from `source` (for models parsed from text).
void repair_geometry(MultiPatch& model, const std::string& source,
                     std::vector<std::string>* notes = nullptr);
void write_geometry(const MultiPatch& multipatch, const std::string& path);

} // namespace mortise
