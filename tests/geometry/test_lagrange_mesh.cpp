#include "core/error.hpp"
#include "geometry/constructors.hpp"
#include "geometry/lagrange_mesh.hpp"
#include "geometry/refinement.hpp"
#include "support/random_patches.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace mortise;

namespace {

/// Number of distinct node positions (to `tolerance`), by sorting.
int distinct_positions(const LagrangeMesh& mesh, double tolerance) {
  std::vector<Eigen::Vector3d> points;
  for (int a = 0; a < mesh.n_nodes(); ++a)
    points.push_back(mesh.nodes.row(a).transpose());
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  int distinct = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool seen = false;
    for (std::size_t j = i; j-- > 0 && points[i].x() - points[j].x() <= tolerance;)
      seen = seen || (points[i] - points[j]).norm() <= tolerance;
    distinct += !seen;
  }
  return distinct;
}

NurbsPatch refined_shell(int p, int n) {
  NurbsPatch patch = spherical_shell_octant({0, 0, 0}, 0.8, 1.0).patches[0];
  for (int d = 0; d < 3; ++d)
    patch = refine(patch, d, std::max(0, p - patch.degree(d)),
                   uniform_split_knots(patch.knot_vector(d), n));
  return patch;
}

} // namespace

TEST(LagrangeBasis, InterpolatesAndDerivatives) {
  for (int p = 1; p <= 4; ++p)
    for (const NodePlacement placement :
         {NodePlacement::equispaced, NodePlacement::gauss_lobatto}) {
      const std::vector<double> nodes = lagrange_nodes(p, placement);
      Eigen::MatrixXd L(3, p + 1), Lp(3, p + 1), Lm(3, p + 1);
      for (int i = 0; i <= p; ++i) {
        lagrange_basis(nodes, nodes[i], 0, L.topRows(1));
        for (int j = 0; j <= p; ++j)
          EXPECT_NEAR(L(0, j), i == j ? 1.0 : 0.0, test::tight_round_off);
      }
      const double t = 0.37, h = 1e-6;
      lagrange_basis(nodes, t, 2, L);
      lagrange_basis(nodes, t + h, 2, Lp);
      lagrange_basis(nodes, t - h, 2, Lm);
      EXPECT_NEAR(L.row(0).sum(), 1.0, test::tight_round_off);
      for (int k = 0; k < 2; ++k)
        EXPECT_LT(((Lp.row(k) - Lm.row(k)) / (2 * h) - L.row(k + 1)).norm(),
                  test::finite_difference * (1 + L.row(k + 1).norm()));
    }
}

TEST(LagrangeMesh, NodesLieOnTheNurbsMap) {
  for (const NodePlacement placement : {NodePlacement::equispaced, NodePlacement::gauss_lobatto}) {
    MultiPatch shell = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
    shell.patches[0] = refined_shell(2, 3);
    const NurbsPatch& patch = shell.patches[0];
    for (int p = 1; p <= 4; ++p) {
      const LagrangeMesh mesh = to_lagrange(shell, {p, placement, false, ""});
      ASSERT_EQ(mesh.n_elements(), patch.n_elements());
      const std::vector<double> t = lagrange_nodes(p, placement);
      const std::array<std::vector<double>, 3> breaks{patch.knot_vector(0).unique_knots(),
                                                      patch.knot_vector(1).unique_knots(),
                                                      patch.knot_vector(2).unique_knots()};
      double worst = 0.0;
      for (int e = 0; e < mesh.n_elements(); ++e) {
        const std::array<int, 3> box{e % 3, (e / 3) % 3, e / 9};
        int a = 0;
        for (int k = 0; k <= p; ++k)
          for (int j = 0; j <= p; ++j)
            for (int i = 0; i <= p; ++i, ++a) {
              const std::array<int, 3> local{i, j, k};
              ParametricPoint xi;
              for (int d = 0; d < 3; ++d)
                xi[d] =
                    breaks[d][box[d]] + t[local[d]] * (breaks[d][box[d] + 1] - breaks[d][box[d]]);
              const Eigen::Vector3d node = mesh.nodes.row(mesh.element_nodes(e)[a]).transpose();
              worst = std::max(worst, (node - evaluate(patch, xi)).norm());
            }
      }
      EXPECT_LT(worst, test::round_off) << "p = " << p;
      // Nodes of the outer surface are on the unit sphere; its quads bound elements of the mesh.
      const BoundaryQuads& outer = mesh.boundaries.at("outer");
      EXPECT_EQ(outer.size(), 9);
      for (const int n : outer.connectivity)
        EXPECT_NEAR(mesh.nodes.row(n).norm(), 1.0, test::round_off);
      // Node count of a block, (n_e p + 1) per direction, less the welded pole: its side of
      // (n_e p + 1)^2 grid nodes collapses to one line of n_e p + 1.
      const int n = 3 * p + 1;
      EXPECT_EQ(mesh.n_nodes(), n * n * n - (n - 1) * n);
      EXPECT_EQ(distinct_positions(mesh, 1e-12), mesh.n_nodes());
    }
  }
}

TEST(LagrangeMesh, LinearMeshReproducesTrilinearBSplineExactly) {
  std::mt19937 rng(60);
  std::vector<KnotVector> kvs;
  for (int d = 0; d < 3; ++d)
    kvs.push_back(test::random_knot_vector(rng, 1, 3));
  MultiPatch model;
  model.patches = {NurbsPatch(
      kvs, ControlNet::Random(kvs[0].n_basis() * kvs[1].n_basis() * kvs[2].n_basis(), 3))};
  const LagrangeMesh mesh = to_lagrange(model, {1, NodePlacement::equispaced, false, ""});
  const NurbsPatch& patch = model.patches[0];
  EXPECT_EQ(mesh.n_nodes(), patch.n_control_points());
  const std::array<int, 3> ne{patch.n_elements(0), patch.n_elements(1), patch.n_elements(2)};
  for (int e = 0; e < mesh.n_elements(); ++e) {
    const std::array<int, 3> box{e % ne[0], (e / ne[0]) % ne[1], e / (ne[0] * ne[1])};
    for (int q = 0; q < 5; ++q) {
      const ParametricPoint t = test::random_point(rng);
      ParametricPoint xi;
      for (int d = 0; d < 3; ++d) {
        const std::vector<double> b = patch.knot_vector(d).unique_knots();
        xi[d] = b[box[d]] + t[d] * (b[box[d] + 1] - b[box[d]]);
      }
      EXPECT_LT((lagrange_point(mesh, e, t) - evaluate(patch, xi)).norm(), test::round_off);
    }
  }
}

TEST(LagrangeMesh, SharedNodesAcrossTheFicheraInterfaces) {
  // The Fichera corner: 7 unit cubes of [-1, 1]^3, built here as boxes with detected interfaces.
  MultiPatch fichera;
  for (int x = -1; x <= 0; ++x)
    for (int y = -1; y <= 0; ++y)
      for (int z = -1; z <= 0; ++z) {
        if (x == 0 && y == -1 && z == 0)
          continue;
        NurbsPatch cube = box({double(x), double(y), double(z)}, {1, 1, 1}).patches[0];
        for (int d = 0; d < 3; ++d)
          cube = refine_uniformly(cube, d, 2);
        fichera.patches.push_back(cube);
      }
  fichera.interfaces = detect_interfaces(fichera, 1e-12);
  ASSERT_EQ(fichera.interfaces.size(), 9u);
  for (int p = 1; p <= 3; ++p) {
    const LagrangeMesh mesh = to_lagrange(fichera, {p, NodePlacement::equispaced, false, ""});
    const int n = 2 * p; // nodes per unit cube edge minus one
    EXPECT_EQ(mesh.n_nodes(), (2 * n + 1) * (2 * n + 1) * (2 * n + 1) - n * n * n);
    EXPECT_EQ(distinct_positions(mesh, 1e-12), mesh.n_nodes()); // no duplicates
  }
}

TEST(LagrangeMesh, TheCollapsedPoleOfASphereOctantIsOneNode) {
  // One element of the octant: its side u = 0 collapses to the pole line, the poles of the two
  // spheres and the points between them; coincident nodes are welded, so every node has its own
  // position and the elements stay connected through the pole.
  const MultiPatch octant = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
  for (int p = 1; p <= 3; ++p) {
    const LagrangeMesh mesh = to_lagrange(octant, {p, NodePlacement::equispaced, false, ""});
    EXPECT_EQ(distinct_positions(mesh, 1e-12), mesh.n_nodes()) << "order " << p;
    // (p+1)^3 grid nodes, of which the p+1 rows of p+1 along the pole are p+1 nodes
    EXPECT_EQ(mesh.n_nodes(), (p + 1) * (p + 1) * (p + 1) - p * (p + 1)) << "order " << p;
  }
}

TEST(LagrangeMesh, BoundaryQuadsPointOutward) {
  const MultiPatch ring = cylindrical_shell_sector({0, 0, 0.525}, 0.475, {0.025, 0.025}, 2.8, 0.8);
  const LagrangeMesh mesh = to_lagrange(ring, {2, NodePlacement::equispaced, false, ""});
  EXPECT_EQ(distinct_positions(mesh, 1e-12), mesh.n_nodes());
  for (const auto& [name, quads] : mesh.boundaries) {
    for (int q = 0; q < quads.size(); ++q) {
      const int* n = quads.connectivity.data() + q * 9;
      const Eigen::Vector3d a = mesh.nodes.row(n[0]), b = mesh.nodes.row(n[2]),
                            c = mesh.nodes.row(n[6]), center = mesh.nodes.row(n[4]);
      const Eigen::Vector3d normal = (b - a).cross(c - a);
      // The element's centre lies behind the face.
      const Eigen::Vector3d inside = lagrange_point(mesh, quads.element[q], {0.5, 0.5, 0.5});
      EXPECT_LT(normal.dot(inside - center), 0.0) << name << " quad " << q;
    }
  }
}

TEST(LagrangeMesh, MatchedResolutionHalvesTheQuadraticElements) {
  MultiPatch shell = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
  NurbsPatch& patch = shell.patches[0];
  Grading grading;
  grading.n_elements = 8;
  grading.toward_max = true;
  patch = grade(patch, 0, grading);
  patch = refine_uniformly(patch, 1, 8);
  patch = grade(patch, 2, grading);
  ASSERT_EQ(patch.n_basis(0), 10); // N2, 8 elements, C^1
  LagrangeConversion matched{2, NodePlacement::equispaced, true, "outer"};
  const LagrangeMesh mesh = to_lagrange(shell, matched);
  // u and v: 4 elements (9 nodes for 10 control points); w (normal to "outer") keeps 8; the pole
  // (u = 0) welds its 9 x 17 nodes into 17.
  EXPECT_EQ(mesh.n_elements(), 4 * 4 * 8);
  EXPECT_EQ(mesh.n_nodes(), 9 * 9 * 17 - 8 * 17);
  // The grading survives: the first matched break is the NURBS model's second breakpoint.
  const std::vector<double> breaks = patch.knot_vector(0).unique_knots();
  // node i = 2 of element 0 ends the first matched element: the NURBS breakpoint 2
  const Eigen::Vector3d corner = mesh.nodes.row(mesh.element_nodes(0)[2]);
  EXPECT_LT((corner - evaluate(patch, {breaks[2], 0, 0})).norm(), test::round_off);
  matched.matched_surface = "nowhere";
  EXPECT_THROW(to_lagrange(shell, matched), Error);
}
