#pragma once
// Shared by the VTK adapters.

#include <optional>
#include <string>

class vtkUnstructuredGrid;

namespace mortise {

/// Writes the grid as an XML .vtu (appended, uncompressed) to a temporary file and renames it into
/// place: no half-written output. Throws mortise::Error naming the file.
/// The XML file version: VTK 9.1 writes 2.2; 1.0 is what other readers (meshio) accept. In a 1.0
/// file VTK reads the points of a VTK_LAGRANGE_HEXAHEDRON in its old order (edges 10 and 11
/// swapped): the writer of such cells must put them so (lagrange_hexahedron_v1_order).
enum class VtuFileVersion { vtk, v1_0 };

/// With `time`: a field array "TimeValue" (one value), the time ParaView shows for the file.
void write_vtu_atomically(vtkUnstructuredGrid* grid, const std::string& path,
                          std::optional<double> time = std::nullopt,
                          VtuFileVersion version = VtuFileVersion::vtk);

/// Turns VTK's own error output and log off (once per process): mortise reports what failed.
void silence_vtk();

/// The VTK library's version (for --version).
std::string vtk_version();

} // namespace mortise
