#include "geometry/io/gmsh_mesh.hpp"

#include "core/error.hpp"
#include "geometry/io/byte_stream.hpp"
#include "geometry/io/file_utilities.hpp"
#include "geometry/io/gmsh_session.hpp"
#include "geometry/io/isolated_reader.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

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

MshContent read_msh_content(const std::string& path) {
  const GmshSession session;
  try {
    gmsh::open(path);
  } catch (const std::exception& e) {
    throw Error(path + ": gmsh cannot read the file (" + e.what() + ")");
  } catch (...) {
    throw Error(path + ": gmsh cannot read the file");
  }
  MshContent content;
  std::vector<double> parametric;
  gmsh::model::mesh::getNodes(content.node_tags, content.coordinates, parametric, -1, -1, false,
                              false);
  std::vector<int> types, surface_types;
  gmsh::model::mesh::getElementTypes(types, 3, -1);
  gmsh::model::mesh::getElementTypes(surface_types, 2, -1);
  types.insert(types.end(), surface_types.begin(), surface_types.end());
  for (const int type : types) {
    MshContent::ElementType t;
    t.type = type;
    int order = 0, n_nodes = 0, n_primary = 0;
    std::vector<double> local;
    gmsh::model::mesh::getElementProperties(type, t.name, t.dim, order, n_nodes, local, n_primary);
    content.element_types.push_back(t);
  }
  gmsh::vectorpair volumes;
  gmsh::model::getEntities(volumes, 3);
  for (const auto& [dim, tag] : volumes) {
    MshContent::Block block;
    block.tag = tag;
    std::vector<int> groups;
    gmsh::model::getPhysicalGroupsForEntity(dim, tag, groups);
    if (!groups.empty())
      gmsh::model::getPhysicalName(dim, groups.front(), block.name);
    gmsh::model::mesh::getElements(block.types, block.element_tags, block.element_nodes, dim, tag);
    content.volumes.push_back(std::move(block));
  }
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, 2);
  for (const auto& [dim, group] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, group, name);
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(dim, group, entities);
    for (const int entity : entities) {
      MshContent::Block block;
      block.name = name;
      block.tag = group;
      gmsh::model::mesh::getElements(block.types, block.element_tags, block.element_nodes, dim,
                                     entity);
      content.surfaces.push_back(std::move(block));
    }
  }
  return content;
}

namespace {

/// gmsh's node order of the hexahedra mortise reads (types 5 and 12) as tensor indices, asked of
/// gmsh once per process (a known element type, no file involved).
const std::vector<int>& hexahedron_node_order(int order) {
  static const std::vector<std::vector<int>> orders = [] {
    const GmshSession session;
    return std::vector<std::vector<int>>{gmsh_to_tensor_order(5), gmsh_to_tensor_order(12)};
  }();
  return orders.at(static_cast<std::size_t>(order - 1));
}

} // namespace

LagrangeMesh lagrange_mesh_from_msh(const MshContent& content, const std::string& path) {
  constexpr std::size_t most = std::numeric_limits<int>::max() / 27;
  const std::size_t n_nodes = content.node_tags.size();
  MORTISE_CHECK(content.coordinates.size() == 3 * n_nodes,
                path << ": gmsh read " << content.coordinates.size() << " coordinates for "
                     << n_nodes << " nodes");
  MORTISE_CHECK(n_nodes <= most, path << ": " << n_nodes << " nodes, more than mortise reads");
  LagrangeMesh mesh;
  std::unordered_map<std::size_t, int> node_index;
  mesh.nodes.resize(static_cast<Eigen::Index>(n_nodes), 3);
  for (std::size_t a = 0; a < n_nodes; ++a) {
    MORTISE_CHECK(node_index.emplace(content.node_tags[a], static_cast<int>(a)).second,
                  path << ": node " << content.node_tags[a] << " is defined twice");
    for (int c = 0; c < 3; ++c)
      mesh.nodes(static_cast<Eigen::Index>(a), c) = content.coordinates[3 * a + c];
  }
  const auto node = [&](std::size_t tag, std::size_t element) {
    const auto found = node_index.find(tag);
    MORTISE_CHECK(found != node_index.end(), path << ": element " << element << " refers to node "
                                                  << tag << ", which the file does not define");
    return found->second;
  };

  // Every element type of the file must be a supported hexahedron or quadrilateral (volumes
  // come first, so that a tetrahedral mesh is reported for its tetrahedra).
  int order = 0;
  for (const MshContent::ElementType& t : content.element_types) {
    if (t.dim == 3) {
      MORTISE_CHECK(t.type == 5 || t.type == 12,
                    path << ": element type " << t.type << " (" << t.name
                         << ") is not supported; mortise reads linear (type 5) and 27-node "
                            "quadratic (type 12) hexahedra");
      const int type_order = t.type == 5 ? 1 : 2;
      MORTISE_CHECK(order == 0 || order == type_order, path << ": hexahedra of orders " << order
                                                            << " and " << type_order
                                                            << " in one file");
      order = type_order;
    } else if (t.dim == 2) {
      MORTISE_CHECK(t.type == 3 || t.type == 10,
                    path << ": element type " << t.type << " (" << t.name
                         << ") is not supported on surfaces; expected quadrilaterals (type 3 or "
                            "10)");
    }
  }
  MORTISE_CHECK(order > 0, path << ": no hexahedra in the file");
  mesh.order = order;
  const int hex_type = gmsh_hexahedron_type(order);
  const std::vector<int>& hex_order = hexahedron_node_order(order);
  const std::size_t n = hex_order.size();
  // the elements of `type` in a block, their node lists checked against their number
  const auto elements_of = [&](const MshContent::Block& block, int type, std::size_t per_element)
      -> std::pair<const std::vector<std::size_t>*, const std::vector<std::size_t>*> {
    MORTISE_CHECK(block.element_tags.size() == block.types.size() &&
                      block.element_nodes.size() == block.types.size(),
                  path << ": gmsh's element lists of entity " << block.tag << " do not match");
    for (std::size_t t = 0; t < block.types.size(); ++t)
      if (block.types[t] == type) {
        const auto& tags = block.element_tags[t];
        const auto& nodes = block.element_nodes[t];
        MORTISE_CHECK(nodes.size() == tags.size() * per_element,
                      path << ": " << tags.size() << " elements of type " << type << " with "
                           << nodes.size() << " node numbers, expected " << per_element << " each");
        return {&tags, &nodes};
      }
    return {nullptr, nullptr};
  };

  // Hexahedra per volume entity; each entity is a region named after its physical group.
  for (const MshContent::Block& block : content.volumes) {
    const auto [tags, nodes] = elements_of(block, hex_type, n);
    if (!tags || tags->empty())
      continue;
    MORTISE_CHECK(static_cast<std::size_t>(mesh.n_elements()) + tags->size() <= most,
                  path << ": more hexahedra than mortise reads");
    const int region_index = static_cast<int>(mesh.region_names.size());
    mesh.region_names.push_back(block.name.empty() ? "volume" + std::to_string(block.tag)
                                                   : block.name);
    for (std::size_t e = 0; e < tags->size(); ++e) {
      const std::size_t first = mesh.connectivity.size();
      mesh.connectivity.resize(first + n);
      for (std::size_t k = 0; k < n; ++k)
        mesh.connectivity[first + hex_order[k]] = node((*nodes)[e * n + k], (*tags)[e]);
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
  const std::size_t per_quad = static_cast<std::size_t>((order + 1) * (order + 1));
  for (const MshContent::Block& block : content.surfaces) {
    const std::string name =
        block.name.empty() ? "surface" + std::to_string(block.tag) : block.name;
    BoundaryQuads& quads = mesh.boundaries[name];
    const auto [tags, nodes] = elements_of(block, quad_type, per_quad);
    for (std::size_t q = 0; tags && q < tags->size(); ++q) {
      std::set<int> corners;
      for (std::size_t k = 0; k < 4; ++k) // the four primary nodes come first in gmsh's order
        corners.insert(node((*nodes)[q * per_quad + k], (*tags)[q]));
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
      MORTISE_CHECK(found, path << ": quadrilateral " << (*tags)[q] << " of physical surface \""
                                << name << "\" is not a face of any hexahedron");
    }
  }
  return mesh;
}

std::string serialize(const MshContent& content) {
  ByteWriter w;
  w.values(content.node_tags);
  w.values(content.coordinates);
  w.integer(static_cast<long long>(content.element_types.size()));
  for (const MshContent::ElementType& t : content.element_types) {
    w.integer(t.type);
    w.integer(t.dim);
    w.text(t.name);
  }
  for (const auto* blocks : {&content.volumes, &content.surfaces}) {
    w.integer(static_cast<long long>(blocks->size()));
    for (const MshContent::Block& b : *blocks) {
      w.text(b.name);
      w.integer(b.tag);
      w.values(b.types);
      for (std::size_t t = 0; t < b.types.size(); ++t) {
        w.values(b.element_tags.at(t));
        w.values(b.element_nodes.at(t));
      }
    }
  }
  return w.take();
}

MshContent deserialize_msh_content(const std::string& bytes) {
  ByteReader r(bytes);
  MshContent content;
  content.node_tags = r.values<std::size_t>();
  content.coordinates = r.values<double>();
  content.element_types.resize(r.count(3 * sizeof(long long)));
  for (MshContent::ElementType& t : content.element_types) {
    t.type = static_cast<int>(r.integer());
    t.dim = static_cast<int>(r.integer());
    t.name = r.text();
  }
  for (auto* blocks : {&content.volumes, &content.surfaces}) {
    blocks->resize(r.count(3 * sizeof(long long)));
    for (MshContent::Block& b : *blocks) {
      b.name = r.text();
      b.tag = static_cast<int>(r.integer());
      b.types = r.values<int>();
      for (std::size_t t = 0; t < b.types.size(); ++t) {
        b.element_tags.push_back(r.values<std::size_t>());
        b.element_nodes.push_back(r.values<std::size_t>());
      }
    }
  }
  MORTISE_CHECK(r.at_end(), "a reader's result is damaged (bytes left over)");
  return content;
}

LagrangeMesh read_msh(const std::string& path) {
  check_input_file(path);
  // gmsh's reader in a child process: a damaged file cannot crash or exhaust mortise
  return lagrange_mesh_from_msh(
      deserialize_msh_content(
          run_isolated(path, "gmsh", [&path] { return serialize(read_msh_content(path)); })),
      path);
}

} // namespace mortise
