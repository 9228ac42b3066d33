// .msh files: written by mortise and read back by gmsh itself; made by gmsh's mesher and read by
// mortise.
#include "core/error.hpp"
#include "geometry/constructors.hpp"
#include "geometry/io/gmsh_mesh.hpp"
#include "geometry/io/gmsh_session.hpp"
#include "geometry/refinement.hpp"
#include "support/tolerances.hpp"

#include <gmsh.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

using namespace mortise;

namespace {

std::string temporary(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mortise_test_" + name)).string();
}

LagrangeMesh shell_mesh(int p) {
  MultiPatch shell = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
  for (int d = 0; d < 3; ++d)
    shell.patches[0] = refine_uniformly(shell.patches[0], d, 2);
  return to_lagrange(shell, {p, NodePlacement::equispaced, false, ""});
}

/// A box meshed by gmsh's own transfinite hexahedral mesher, of order 1 or 2, with a physical
/// volume "block" and physical surfaces "bottom" (z = 0) and "top" (z = 1).
void mesh_box_with_gmsh(const std::string& path, int order, bool tetrahedra = false) {
  const GmshSession session;
  gmsh::model::add("box");
  const int volume = gmsh::model::occ::addBox(0, 0, 0, 2, 1, 1);
  gmsh::model::occ::synchronize();
  if (!tetrahedra) {
    gmsh::vectorpair curves, surfaces;
    gmsh::model::getEntities(curves, 1);
    gmsh::model::getEntities(surfaces, 2);
    for (const auto& [dim, tag] : curves)
      gmsh::model::mesh::setTransfiniteCurve(tag, 4);
    for (const auto& [dim, tag] : surfaces) {
      gmsh::model::mesh::setTransfiniteSurface(tag);
      gmsh::model::mesh::setRecombine(2, tag);
    }
    gmsh::model::mesh::setTransfiniteVolume(volume);
  }
  gmsh::vectorpair bottom, top;
  gmsh::model::getEntitiesInBoundingBox(-0.1, -0.1, -0.1, 2.1, 1.1, 0.1, bottom, 2);
  gmsh::model::getEntitiesInBoundingBox(-0.1, -0.1, 0.9, 2.1, 1.1, 1.1, top, 2);
  gmsh::model::setPhysicalName(3, gmsh::model::addPhysicalGroup(3, {volume}), "block");
  gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {bottom[0].second}), "bottom");
  gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {top[0].second}), "top");
  gmsh::option::setNumber("Mesh.SecondOrderIncomplete", 0);
  gmsh::model::mesh::generate(3);
  gmsh::model::mesh::setOrder(order);
  gmsh::write(path);
}

} // namespace

TEST(GmshMesh, WrittenFileReadBackByGmsh) {
  for (const MshVersion version : {MshVersion::v41, MshVersion::v22})
    for (int p = 1; p <= 4; ++p) {
      const LagrangeMesh mesh = shell_mesh(p);
      const std::string path = temporary("shell.msh");
      write_msh(mesh, path, "shell", version);
      const GmshSession session;
      gmsh::open(path);
      std::vector<std::size_t> node_tags;
      std::vector<double> coordinates, parametric;
      gmsh::model::mesh::getNodes(node_tags, coordinates, parametric, -1, -1, false, false);
      EXPECT_EQ(static_cast<int>(node_tags.size()), mesh.n_nodes());
      std::vector<int> types;
      gmsh::model::mesh::getElementTypes(types, 3);
      ASSERT_EQ(types, std::vector<int>{gmsh_hexahedron_type(p)});
      std::vector<std::size_t> element_tags, element_nodes;
      gmsh::model::mesh::getElementsByType(types[0], element_tags, element_nodes);
      ASSERT_EQ(static_cast<int>(element_tags.size()), mesh.n_elements());
      // Nodes of every element, in gmsh's reference order, sit at the element map's points.
      std::string name;
      int dim, order, n_nodes, n_primary;
      std::vector<double> reference;
      gmsh::model::mesh::getElementProperties(types[0], name, dim, order, n_nodes, reference,
                                              n_primary);
      double worst = 0.0;
      for (std::size_t e = 0; e < element_tags.size(); ++e)
        for (int k = 0; k < n_nodes; ++k) {
          std::vector<double> x, pc;
          gmsh::model::mesh::getNode(element_nodes[e * n_nodes + k], x, pc);
          const ParametricPoint t{(reference[3 * k] + 1) / 2, (reference[3 * k + 1] + 1) / 2,
                                  (reference[3 * k + 2] + 1) / 2};
          const Eigen::Vector3d expected = lagrange_point(mesh, static_cast<int>(e), t);
          worst = std::max(worst, (Eigen::Vector3d(x[0], x[1], x[2]) - expected).norm());
        }
      EXPECT_LT(worst, test::round_off) << "p = " << p;
      // Physical groups: the body and every named boundary, with quadrilaterals of the same order.
      gmsh::vectorpair groups;
      gmsh::model::getPhysicalGroups(groups);
      std::set<std::string> names;
      for (const auto& [group_dim, tag] : groups) {
        std::string group_name;
        gmsh::model::getPhysicalName(group_dim, tag, group_name);
        names.insert(group_name);
      }
      EXPECT_EQ(names, (std::set<std::string>{"shell", "inner", "outer", "equator", "axis",
                                              "symmetry_xz", "symmetry_yz"}));
      gmsh::model::mesh::getElementTypes(types, 2);
      EXPECT_EQ(types, std::vector<int>{gmsh_quadrilateral_type(p)});
      std::filesystem::remove(path);
    }
}

TEST(GmshMesh, ReadsHexahedraMadeByGmsh) {
  for (int order = 1; order <= 2; ++order) {
    const std::string path = temporary("box" + std::to_string(order) + ".msh");
    mesh_box_with_gmsh(path, order);
    const LagrangeMesh mesh = read_msh(path);
    EXPECT_EQ(mesh.order, order);
    EXPECT_EQ(mesh.n_elements(), 27); // 3 x 3 x 3 hexahedra
    EXPECT_EQ(mesh.n_nodes(), (3 * order + 1) * (3 * order + 1) * (3 * order + 1));
    EXPECT_EQ(mesh.region_names, std::vector<std::string>{"block"});
    ASSERT_EQ(mesh.boundaries.size(), 2u);
    const BoundaryQuads& bottom = mesh.boundaries.at("bottom");
    EXPECT_EQ(bottom.size(), 9);
    // Re-oriented outward: the bottom quads' normals point down (-z).
    for (int q = 0; q < bottom.size(); ++q) {
      const int* n = bottom.connectivity.data() + q * mesh.nodes_per_face();
      const Eigen::Vector3d a = mesh.nodes.row(n[0]), b = mesh.nodes.row(n[order]),
                            c = mesh.nodes.row(n[order * (order + 1)]);
      EXPECT_LT((b - a).cross(c - a).z(), 0.0);
      for (int k = 0; k < mesh.nodes_per_face(); ++k)
        EXPECT_NEAR(mesh.nodes(n[k], 2), 0.0, test::tight_round_off);
    }
    // Every hexahedron maps its reference cube with positive volume: the tensor order is right.
    for (int e = 0; e < mesh.n_elements(); ++e) {
      const Eigen::Vector3d o = lagrange_point(mesh, e, {0, 0, 0});
      const Eigen::Vector3d x = lagrange_point(mesh, e, {1, 0, 0}) - o,
                            y = lagrange_point(mesh, e, {0, 1, 0}) - o,
                            z = lagrange_point(mesh, e, {0, 0, 1}) - o;
      EXPECT_GT(std::abs(x.dot(y.cross(z))), 1e-3);
    }
    std::filesystem::remove(path);
  }
}

TEST(GmshMesh, RejectsOtherElementTypes) {
  const std::string path = temporary("tets.msh");
  mesh_box_with_gmsh(path, 1, true);
  try {
    read_msh(path);
    FAIL() << "tetrahedra were accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("element type 4 (Tetrahedron 4) is not supported"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(read_msh(temporary("missing.msh")), Error);
}

TEST(GmshMesh, WhatGmshReadCrossesTheProcessBoundaryExactly) {
  const std::string path = temporary("content.msh");
  const LagrangeMesh mesh = shell_mesh(2);
  write_msh(mesh, path, "shell");
  const MshContent content = read_msh_content(path);
  const MshContent back = deserialize_msh_content(serialize(content));
  EXPECT_EQ(back.node_tags, content.node_tags);
  EXPECT_EQ(back.coordinates, content.coordinates);
  ASSERT_EQ(back.element_types.size(), content.element_types.size());
  ASSERT_EQ(back.volumes.size(), 1u);
  EXPECT_EQ(back.volumes[0].name, "shell");
  EXPECT_EQ(back.volumes[0].element_nodes, content.volumes[0].element_nodes);
  ASSERT_EQ(back.surfaces.size(), content.surfaces.size());
  EXPECT_EQ(back.surfaces.back().element_tags, content.surfaces.back().element_tags);
  const LagrangeMesh read = lagrange_mesh_from_msh(back, path);
  ASSERT_EQ(read.n_nodes(), mesh.n_nodes());
  EXPECT_LT((read.nodes - mesh.nodes).cwiseAbs().maxCoeff(), test::round_off); // written as text
  EXPECT_EQ(read.connectivity, mesh.connectivity);
  EXPECT_EQ(read.boundaries.size(), mesh.boundaries.size());
  std::filesystem::remove(path);
  // damaged bytes are an error, not a crash
  const std::string bytes = serialize(content);
  for (const std::size_t keep :
       {std::size_t(0), std::size_t(5), bytes.size() / 2, bytes.size() - 1})
    EXPECT_THROW(deserialize_msh_content(bytes.substr(0, keep)), Error) << keep;
}

TEST(GmshMesh, DamagedContentIsAnErrorNamingTheFile) {
  const std::string path = temporary("damaged_content.msh");
  write_msh(shell_mesh(1), path, "shell");
  const MshContent sound = read_msh_content(path);
  std::filesystem::remove(path);
  const auto message = [&](const MshContent& content) {
    try {
      lagrange_mesh_from_msh(content, "d.msh");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  MshContent content = sound;
  content.volumes[0].element_nodes[0][7] = 999999; // a node the file does not define
  EXPECT_NE(message(content).find("d.msh: element 1 refers to node 999999, which the file does "
                                  "not define"),
            std::string::npos)
      << message(content);
  content = sound;
  content.node_tags[1] = content.node_tags[0];
  EXPECT_NE(message(content).find("d.msh: node 1 is defined twice"), std::string::npos)
      << message(content);
  content = sound;
  content.volumes[0].element_nodes[0].pop_back();
  EXPECT_NE(message(content).find("expected 8 each"), std::string::npos) << message(content);
  content = sound;
  content.coordinates.pop_back();
  EXPECT_NE(message(content).find("coordinates for"), std::string::npos) << message(content);
  content = sound;
  content.surfaces[0].element_nodes[0][0] = content.volumes[0].element_nodes[0][7];
  EXPECT_NE(message(content).find("is not a face of any hexahedron"), std::string::npos)
      << message(content);
}
