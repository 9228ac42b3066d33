#pragma once
// CAD exchange through gmsh's OpenCASCADE kernel (gmsh 4.8): NURBS surfaces to STEP and BREP with
// their rational weights, and B-spline / NURBS surfaces back from STEP, IGES and BREP files with
// their exact control nets (through brep_surfaces.hpp).

#include "geometry/multipatch.hpp"

#include <string>
#include <vector>

namespace mortise {

/// Writes NURBS surfaces as OpenCASCADE B-spline surfaces (gmsh::model::occ::addBSplineSurface),
/// to .step/.stp or .brep by extension: the patches of a surface model, or the boundary faces
/// (boundary(patch, side) of every side in no interface, collapsed faces left out) of a volume
/// model. Returns the number of surfaces written.
int export_cad(const MultiPatch& multipatch, const std::string& path);

struct ImportedSurfaces {
  std::vector<NurbsPatch> surfaces; ///< in the order of the file's surface records
  std::vector<std::string> skipped; ///< surfaces that are not B-spline or Bezier surfaces
};

/// Reads a .step/.stp, .iges/.igs or .brep file and recovers every B-spline and Bezier surface
/// exactly. Location transformations of faces are not applied (gmsh and mortise's own files
/// carry none).
ImportedSurfaces import_cad(const std::string& path);

} // namespace mortise
