#pragma once
// The B-spline and Bezier surfaces of an OpenCASCADE .brep text file (BRepTools format), with
// their exact poles, weights, knots and multiplicities. gmsh 4.8 cannot return a CAD surface's
// control net, so mortise imports CAD files by letting gmsh write them as .brep and reading the
// records of its "Surfaces" section here.
//
// Record layout (OpenCASCADE's BRep format): a B-spline surface is
//   9 urational vrational uperiodic vperiodic udegree vdegree nupoles nvpoles nuknots nvknots
//   poles (u outer, v inner loop): x y z [w]
//   u knots: value multiplicity ...   v knots: value multiplicity ...
// a Bezier surface is "8 urational vrational udegree vdegree" and its poles. The other surface
// kinds (plane, cylinder, ..., trimmed, offset) are parsed so that they can be skipped; the basis
// surface of a rectangular trimmed surface (10) is taken as it is.

#include "geometry/nurbs_patch.hpp"

#include <string>
#include <vector>

namespace mortise {

struct BrepSurfaces {
  std::vector<NurbsPatch> surfaces; ///< every B-spline and Bezier surface, in file order
  std::vector<int> record;          ///< the 1-based index of each in the Surfaces section
  std::vector<std::string> skipped; ///< descriptions of the records that are not NURBS
};

/// Parses the Surfaces section; `source` names the file in error messages.
BrepSurfaces parse_brep_surfaces(const std::string& text, const std::string& source);

} // namespace mortise
