#pragma once
// Shared by the VTK adapters.

#include <optional>
#include <string>

class vtkUnstructuredGrid;

namespace mortise {

/// Writes the grid as an XML .vtu (appended, uncompressed) to a temporary file and renames it into
/// place: no half-written output. Throws mortise::Error naming the file.
/// With `time`: a field array "TimeValue" (one value), the time ParaView shows for the file.
void write_vtu_atomically(vtkUnstructuredGrid* grid, const std::string& path,
                          std::optional<double> time = std::nullopt);

/// The VTK library's version (for --version).
std::string vtk_version();

} // namespace mortise
