// A patch closed on itself, read from a file that says nothing of it: the G+Smo hollow cylinder
// of tests/data/closed_cylinder.xml (one left-handed patch, the full circle in u with C0 knots,
// u_min and u_max coincident) under internal pressure, as NURBS and as L2, against the closed
// form of the thick-walled cylinder in plane strain. A seam that were not tied would open like a
// C-ring; a patch that were not reoriented would be refused by the discretization.
#include "analysis/static_solver.hpp"
#include "geometry/io/geometry_file.hpp"
#include "geometry/lagrange_mesh.hpp"
#include "geometry/refinement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace mortise;

namespace {

const std::string cylinder_file = std::string(MORTISE_TEST_DATA_DIR) + "/closed_cylinder.xml";
constexpr double ri = 1.0, ro = 1.25, pressure = 1e-3, E = 1.0, nu = 0.3;

/// Plane strain (ends held in z): u_r = (1 + nu) p ri^2 / (E (ro^2 - ri^2)) ((1 - 2 nu) r + ro^2 /
/// r).
double exact_ur(double r) {
  return (1 + nu) * pressure * ri * ri / (E * (ro * ro - ri * ri)) *
         ((1 - 2 * nu) * r + ro * ro / r);
}

MultiPatch refined_cylinder() {
  std::vector<std::string> notes;
  MultiPatch cylinder = read_geometry(cylinder_file, &notes);
  EXPECT_EQ(notes.size(), 2u); // reoriented, and the seam tied
  NurbsPatch& patch = cylinder.patches[0];
  patch = refine_uniformly(patch, 0, 4);                                     // 16 around
  patch = refine(patch, 1, 1, uniform_split_knots(patch.knot_vector(1), 4)); // radial: 4, degree 2
  cylinder.boundaries["inner"] = {{0, Side::v_min}};
  return cylinder;
}

struct CylinderResult {
  double worst_ur = 0.0;      ///< max |u_r - exact| / exact u_r(ri) over the quadrature points
  double worst_tangent = 0.0; ///< max |u_theta| + |u_z| relative to u_r(ri)
  int nodes = 0;
};

CylinderResult solve(const BodyDiscretization& mesh) {
  std::vector<Body> bodies;
  bodies.push_back({"cylinder", mesh, LinearElastic{LameParameters::from_young_poisson(E, nu)}});
  // Plane strain: z held on both ends; the rigid motions in the plane removed where the symmetric
  // solution has them zero anyway (u_y at 180 degrees, u_x at 90 and 270 degrees), and nothing
  // held at the seam (0 degrees), which a symmetry condition there would close by itself.
  LoadCase loads;
  std::vector<int> ends, on_y0, on_x0;
  for (int a = 0; a < mesh.reference_nodes.rows(); ++a) {
    const Eigen::Vector3d X = mesh.reference_nodes.row(a);
    if (std::abs(X.z()) < 1e-12 || std::abs(X.z() - 1) < 1e-12)
      ends.push_back(a);
    if (std::abs(X.y()) < 1e-12 && X.x() < 0)
      on_y0.push_back(a);
    if (std::abs(X.x()) < 1e-12)
      on_x0.push_back(a);
  }
  loads.displacements.push_back({0, ends, 2, 0.0, {}});
  loads.displacements.push_back({0, on_y0, 1, 0.0, {}});
  loads.displacements.push_back({0, on_x0, 0, 0.0, {}});
  loads.face_loads.push_back({FaceLoad::Kind::pressure, 0, "inner", pressure, {}, {}});
  StaticSolver solver(bodies, loads, NewtonSettings{});
  std::ostringstream log;
  const StepRecord step = solver.solve_to(1.0, Verbosity::quiet, log);
  EXPECT_TRUE(step.converged) << step.failure;
  CylinderResult result;
  result.nodes = static_cast<int>(mesh.reference_nodes.rows());
  const double scale = exact_ur(ri);
  for (const ElementGeometry& element : bodies[0].mesh.elements) {
    Eigen::MatrixXd u_e(element.nodes.size(), 3);
    for (std::size_t a = 0; a < element.nodes.size(); ++a)
      for (int i = 0; i < 3; ++i)
        u_e(a, i) = solver.displacement()[solver.dofs().dof(0, element.nodes[a], i)];
    for (int q = 0; q < element.n_quadrature_points(); ++q) {
      const Eigen::Vector3d X = element.points.row(q);
      const double r = std::hypot(X.x(), X.y());
      const Eigen::Vector3d er(X.x() / r, X.y() / r, 0), et(-er.y(), er.x(), 0);
      const Eigen::Vector3d uh = u_e.transpose() * element.values.row(q).transpose();
      result.worst_ur = std::max(result.worst_ur, std::abs(uh.dot(er) - exact_ur(r)) / scale);
      result.worst_tangent =
          std::max(result.worst_tangent, (std::abs(uh.dot(et)) + std::abs(uh.z())) / scale);
    }
  }
  return result;
}

} // namespace

TEST(ClosedCylinder, NurbsMatchesTheThickWalledCylinderWithNoJumpAtTheSeam) {
  const MultiPatch cylinder = refined_cylinder();
  const CylinderResult r = solve(discretize(cylinder, QuadratureChoice::p_plus_1));
  // 21 x 6 x 2 control points (u: 9 + 12 new single knots): the seam's last column in u is
  // welded to the first
  EXPECT_EQ(r.nodes, 20 * 6 * 2);
  EXPECT_LT(r.worst_ur, 1e-3);
  EXPECT_LT(r.worst_tangent, 1e-3);
}

TEST(ClosedCylinder, L2MatchesTheThickWalledCylinderWithNoJumpAtTheSeam) {
  const MultiPatch cylinder = refined_cylinder();
  const LagrangeMesh mesh = to_lagrange(cylinder, {2, NodePlacement::equispaced, false, ""});
  const LagrangeMeshStatistics statistics = mesh_statistics(mesh);
  EXPECT_GT(statistics.min_det_j, 0.0); // right-handed hexahedra
  EXPECT_EQ(statistics.inverted_elements, 0);
  const CylinderResult r = solve(discretize(mesh, QuadratureChoice::two_p));
  EXPECT_EQ(r.nodes, 32 * 9 * 3); // 16 x 4 x 1 quadratic hexahedra, closed around
  EXPECT_LT(r.worst_ur, 1e-3);
  EXPECT_LT(r.worst_tangent, 1e-3);
}
