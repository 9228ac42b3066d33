#pragma once
// .msh files through the gmsh C++ API (gmsh 4.8, libgmsh-dev).
//
// Writing: hexahedra of order 1..4 (gmsh types 5, 12, 92, 93) and boundary quadrilaterals of the
// same order (3, 10, 36, 37), node order taken from gmsh::model::mesh::getElementProperties;
// physical groups: one volume named after the body, one surface per named boundary.
// Reading: linear and quadratic hexahedra (types 5 and 12) with their physical groups, as a
// LagrangeMesh: physical volumes become regions, physical surfaces of quadrilaterals become named
// boundaries (re-oriented outward from the hexahedron they bound). Other element types are
// rejected with a message naming them.

#include "geometry/lagrange_mesh.hpp"

#include <string>

namespace mortise {

enum class MshVersion { v41, v22 };

void write_msh(const LagrangeMesh& mesh, const std::string& path, const std::string& body_name,
               MshVersion version = MshVersion::v41);

LagrangeMesh read_msh(const std::string& path);

/// gmsh's element type of a hexahedron / quadrilateral of the given order (1..4).
int gmsh_hexahedron_type(int order);
int gmsh_quadrilateral_type(int order);

/// For gmsh's element type, the mortise tensor index (i + (p+1)(j + (p+1)k)) of each of its nodes
/// in gmsh's order, from the element's reference coordinates in [-1, 1]^dim.
std::vector<int> gmsh_to_tensor_order(int element_type);

} // namespace mortise
