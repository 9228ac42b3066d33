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

#include <cstddef>
#include <string>
#include <vector>

namespace mortise {

enum class MshVersion { v41, v22 };

void write_msh(const LagrangeMesh& mesh, const std::string& path, const std::string& body_name,
               MshVersion version = MshVersion::v41);

LagrangeMesh read_msh(const std::string& path);

/// The two halves of read_msh. What gmsh reads of a file, as plain data: read_msh_content runs
/// gmsh in the calling process (read_msh runs it in a child, see isolated_reader.hpp), and
/// lagrange_mesh_from_msh checks and converts it in mortise's own process, where a damaged file
/// can only make it throw an Error naming `path`.
struct MshContent {
  struct ElementType {
    int type = 0, dim = 0;
    std::string name;
  };
  struct Block {      // the elements of one entity (a volume, or a surface of a physical group)
    std::string name; // the physical group's name ("" for none)
    int tag = 0;      // the entity's or the physical group's tag
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> element_tags, element_nodes; // per type
  };
  std::vector<std::size_t> node_tags;
  std::vector<double> coordinates; // 3 per node
  std::vector<ElementType> element_types;
  std::vector<Block> volumes, surfaces;
};

MshContent read_msh_content(const std::string& path);
LagrangeMesh lagrange_mesh_from_msh(const MshContent& content, const std::string& path);
std::string serialize(const MshContent& content);
MshContent deserialize_msh_content(const std::string& bytes);

/// gmsh's element type of a hexahedron / quadrilateral of the given order (1..4).
int gmsh_hexahedron_type(int order);
int gmsh_quadrilateral_type(int order);

/// For gmsh's element type, the mortise tensor index (i + (p+1)(j + (p+1)k)) of each of its nodes
/// in gmsh's order, from the element's reference coordinates in [-1, 1]^dim.
std::vector<int> gmsh_to_tensor_order(int element_type);

} // namespace mortise
