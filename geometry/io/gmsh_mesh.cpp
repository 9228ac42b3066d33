#include "geometry/io/gmsh_mesh.hpp"

#include "geometry/error.hpp"
#include "geometry/io/file_utilities.hpp"
#include "geometry/io/gmsh_session.hpp"
#include "geometry/io/isolated_reader.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace mortise {

int gmsh_hexahedron_type(int order) {
  static const int types[] = {5, 12, 92, 93};
  MORTISE_CHECK(order >= 1 && order <= 4,
                "gmsh hexahedra of order 1 to 4 are supported, got " << order);
  return types[order - 1];
}

int gmsh_quadrilateral_type(int order) {
  static const int types[] = {3, 10, 36, 37};
  MORTISE_CHECK(order >= 1 && order <= 4,
                "gmsh quadrilaterals of order 1 to 4 are supported, got " << order);
  return types[order - 1];
}

std::vector<int> gmsh_to_tensor_order(int element_type) {
  std::string name;
  int dim = 0, order = 0, n_nodes = 0, n_primary = 0;
  std::vector<double> coordinates;
  gmsh::model::mesh::getElementProperties(element_type, name, dim, order, n_nodes, coordinates,
                                          n_primary);
  std::vector<int> tensor(n_nodes);
  for (int n = 0; n < n_nodes; ++n) {
    int index = 0;
    int stride = 1;
    for (int d = 0; d < dim; ++d) {
      // reference coordinates in [-1, 1]: node i of a direction sits at -1 + 2 i / p
      const double x = coordinates[n * dim + d];
      index += static_cast<int>(std::lround((x + 1.0) / 2.0 * order)) * stride;
      stride *= order + 1;
    }
    tensor[n] = index;
  }
  return tensor;
}

void write_msh(const LagrangeMesh& mesh, const std::string& path, const std::string& body_name,
               MshVersion version) {
  const GmshSession session;
  gmsh::model::add(body_name);
  const int volume = gmsh::model::addDiscreteEntity(3);
  std::vector<std::size_t> node_tags(mesh.n_nodes());
  std::vector<double> coordinates(3 * mesh.n_nodes());
  for (int a = 0; a < mesh.n_nodes(); ++a) {
    node_tags[a] = a + 1;
    for (int c = 0; c < 3; ++c)
      coordinates[3 * a + c] = mesh.nodes(a, c);
  }
  gmsh::model::mesh::addNodes(3, volume, node_tags, coordinates);

  const int hex_type = gmsh_hexahedron_type(mesh.order);
  const std::vector<int> hex_order = gmsh_to_tensor_order(hex_type);
  std::vector<std::size_t> element_tags, element_nodes;
  std::size_t next_tag = 1;
  for (int e = 0; e < mesh.n_elements(); ++e) {
    element_tags.push_back(next_tag++);
    for (const int a : hex_order)
      element_nodes.push_back(mesh.element_nodes(e)[a] + 1);
  }
  gmsh::model::mesh::addElementsByType(volume, hex_type, element_tags, element_nodes);
  gmsh::model::setPhysicalName(3, gmsh::model::addPhysicalGroup(3, {volume}), body_name);

  const int quad_type = gmsh_quadrilateral_type(mesh.order);
  const std::vector<int> quad_order = gmsh_to_tensor_order(quad_type);
  for (const auto& [name, quads] : mesh.boundaries) {
    const int surface = gmsh::model::addDiscreteEntity(2);
    std::vector<std::size_t> tags, nodes;
    for (int q = 0; q < quads.size(); ++q) {
      tags.push_back(next_tag++);
      for (const int a : quad_order)
        nodes.push_back(quads.connectivity[q * mesh.nodes_per_face() + a] + 1);
    }
    gmsh::model::mesh::addElementsByType(surface, quad_type, tags, nodes);
    gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {surface}), name);
  }
  gmsh::option::setNumber("Mesh.MshFileVersion", version == MshVersion::v41 ? 4.1 : 2.2);
  gmsh::option::setNumber("Mesh.Binary", 0);
  const std::string temporary = temporary_beside(path, ".msh");
  gmsh::write(temporary);
  move_into_place(temporary, path);
}

namespace {

/// The six faces of a hexahedron of order p in tensor indices, each in the orientation of
/// boundary(patch, side): the Side, then (p+1)^2 local node indices.
std::vector<std::pair<Side, std::vector<int>>> hexahedron_faces(int p) {
  std::vector<std::pair<Side, std::vector<int>>> faces;
  for (int s = 1; s <= 6; ++s) {
    const Side side = static_cast<Side>(s);
    const int d = side_direction(side);
    const bool is_max = side_is_max(side);
    const int f0 = is_max ? (d + 1) % 3 : (d + 2) % 3;
    const int f1 = is_max ? (d + 2) % 3 : (d + 1) % 3;
    std::vector<int> local;
    for (int j = 0; j <= p; ++j)
      for (int i = 0; i <= p; ++i) {
        std::array<int, 3> ijk{0, 0, 0};
        ijk[d] = is_max ? p : 0;
        ijk[f0] = i;
        ijk[f1] = j;
        local.push_back(ijk[0] + (p + 1) * (ijk[1] + (p + 1) * ijk[2]));
      }
    faces.emplace_back(side, std::move(local));
  }
  return faces;
}

} // namespace

namespace {

LagrangeMesh read_msh_here(const std::string& path) {
  const GmshSession session;
  try {
    gmsh::open(path);
  } catch (const std::exception& e) {
    throw Error(path + ": gmsh cannot read the file (" + e.what() + ")");
  } catch (...) {
    throw Error(path + ": gmsh cannot read the file");
  }
  LagrangeMesh mesh;
  std::vector<std::size_t> node_tags;
  std::vector<double> coordinates, parametric;
  gmsh::model::mesh::getNodes(node_tags, coordinates, parametric, -1, -1, false, false);
  std::map<std::size_t, int> node_index;
  mesh.nodes.resize(static_cast<int>(node_tags.size()), 3);
  for (std::size_t a = 0; a < node_tags.size(); ++a) {
    node_index[node_tags[a]] = static_cast<int>(a);
    for (int c = 0; c < 3; ++c)
      mesh.nodes(static_cast<int>(a), c) = coordinates[3 * a + c];
  }

  // Every element type of the file must be a supported hexahedron or quadrilateral.
  // Volumes first, so that a tetrahedral mesh is reported for its tetrahedra.
  std::vector<int> types, surface_types;
  gmsh::model::mesh::getElementTypes(types, 3, -1);
  gmsh::model::mesh::getElementTypes(surface_types, 2, -1);
  types.insert(types.end(), surface_types.begin(), surface_types.end());
  int order = 0;
  for (const int type : types) {
    std::string name;
    int dim = 0, type_order = 0, n_nodes = 0, n_primary = 0;
    std::vector<double> local;
    gmsh::model::mesh::getElementProperties(type, name, dim, type_order, n_nodes, local, n_primary);
    if (dim == 3) {
      MORTISE_CHECK(type == 5 || type == 12,
                    path << ": element type " << type << " (" << name
                         << ") is not supported; mortise reads linear (type 5) and 27-node "
                            "quadratic (type 12) hexahedra");
      MORTISE_CHECK(order == 0 || order == type_order, path << ": hexahedra of orders " << order
                                                            << " and " << type_order
                                                            << " in one file");
      order = type_order;
    } else if (dim == 2) {
      MORTISE_CHECK(type == 3 || type == 10,
                    path << ": element type " << type << " (" << name
                         << ") is not supported on surfaces; expected quadrilaterals (type 3 or "
                            "10)");
    }
  }
  MORTISE_CHECK(order > 0, path << ": no hexahedra in the file");
  mesh.order = order;
  const int hex_type = gmsh_hexahedron_type(order);
  const std::vector<int> hex_order = gmsh_to_tensor_order(hex_type);

  // Hexahedra per volume entity; each entity is a region named after its physical group.
  std::map<std::size_t, int> element_index; // gmsh tag -> hexahedron
  gmsh::vectorpair volumes;
  gmsh::model::getEntities(volumes, 3);
  for (const auto& [dim, tag] : volumes) {
    std::vector<std::size_t> tags, nodes;
    gmsh::model::mesh::getElementsByType(hex_type, tags, nodes, tag);
    if (tags.empty())
      continue;
    std::vector<int> groups;
    gmsh::model::getPhysicalGroupsForEntity(dim, tag, groups);
    std::string region;
    if (!groups.empty())
      gmsh::model::getPhysicalName(dim, groups.front(), region);
    if (region.empty())
      region = "volume" + std::to_string(tag);
    const int region_index = static_cast<int>(mesh.region_names.size());
    mesh.region_names.push_back(region);
    const std::size_t n = hex_order.size();
    for (std::size_t e = 0; e < tags.size(); ++e) {
      const std::size_t first = mesh.connectivity.size();
      mesh.connectivity.resize(first + n);
      for (std::size_t k = 0; k < n; ++k)
        mesh.connectivity[first + hex_order[k]] = node_index.at(nodes[e * n + k]);
      element_index[tags[e]] = mesh.n_elements();
      mesh.element_patch.push_back(region_index);
    }
  }

  // Named boundaries: quadrilaterals of physical surfaces, matched to the face of the hexahedron
  // they bound and re-oriented outward (the file's own quad orientation is not relied on).
  std::vector<std::vector<int>> hexes_of_node(mesh.n_nodes());
  for (int e = 0; e < mesh.n_elements(); ++e)
    for (int a = 0; a < mesh.nodes_per_element(); ++a)
      hexes_of_node[mesh.element_nodes(e)[a]].push_back(e);
  const auto faces = hexahedron_faces(order);
  const int quad_type = gmsh_quadrilateral_type(order);
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, 2);
  for (const auto& [dim, group] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, group, name);
    if (name.empty())
      name = "surface" + std::to_string(group);
    BoundaryQuads& quads = mesh.boundaries[name];
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(dim, group, entities);
    for (const int entity : entities) {
      std::vector<std::size_t> tags, nodes;
      gmsh::model::mesh::getElementsByType(quad_type, tags, nodes, entity);
      const std::size_t n = nodes.size() / std::max<std::size_t>(tags.size(), 1);
      for (std::size_t q = 0; q < tags.size(); ++q) {
        std::set<int> corners;
        for (std::size_t k = 0; k < 4; ++k) // the four primary nodes come first in gmsh's order
          corners.insert(node_index.at(nodes[q * n + k]));
        bool found = false;
        for (const int e : hexes_of_node[*corners.begin()]) {
          for (const auto& [side, local] : faces) {
            const int p1 = order;
            const std::set<int> face_corners{mesh.element_nodes(e)[local[0]],
                                             mesh.element_nodes(e)[local[p1]],
                                             mesh.element_nodes(e)[local[p1 * (p1 + 1)]],
                                             mesh.element_nodes(e)[local[(p1 + 1) * (p1 + 1) - 1]]};
            if (face_corners != corners)
              continue;
            for (const int a : local)
              quads.connectivity.push_back(mesh.element_nodes(e)[a]);
            quads.element.push_back(e);
            quads.side.push_back(side);
            found = true;
            break;
          }
          if (found)
            break;
        }
        MORTISE_CHECK(found, path << ": quadrilateral " << tags[q] << " of physical surface \""
                                  << name << "\" is not a face of any hexahedron");
      }
    }
  }
  return mesh;
}

} // namespace

LagrangeMesh read_msh(const std::string& path) {
  check_input_file(path);
  // gmsh's reader in a child process: a damaged file cannot crash or exhaust mortise
  return deserialize_lagrange_mesh(
      run_isolated(path, "gmsh", [&path] { return serialize(read_msh_here(path)); }));
}

} // namespace mortise
