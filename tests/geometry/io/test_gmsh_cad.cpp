// CAD exchange: NURBS surfaces to STEP / BREP through OpenCASCADE and back, exactly.
#include "core/error.hpp"
#include "geometry/constructors.hpp"
#include "geometry/io/brep_surfaces.hpp"
#include "geometry/io/gmsh_cad.hpp"
#include "geometry/io/gmsh_session.hpp"
#include "geometry/quadrature.hpp"
#include "geometry/refinement.hpp"
#include "support/random_patches.hpp"
#include "support/tolerances.hpp"

#include <gmsh.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

using namespace mortise;

namespace {

std::string temporary(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mortise_test_" + name)).string();
}

MultiPatch refined_shell() {
  MultiPatch shell = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
  NurbsPatch& patch = shell.patches[0];
  patch = refine(patch, 0, 1, uniform_split_knots(patch.knot_vector(0), 3));
  patch = refine_uniformly(patch, 1, 2);
  return shell;
}

/// Largest distance over random parameters between a and b (same parametric domain).
double distance(const NurbsPatch& a, const NurbsPatch& b, std::mt19937& rng) {
  double worst = 0.0;
  for (int q = 0; q < 200; ++q) {
    const ParametricPoint xi = test::random_point(rng);
    worst = std::max(worst, (evaluate(a, xi) - evaluate(b, xi)).norm());
  }
  return worst;
}

} // namespace

TEST(GmshCad, StepAndBrepRoundTripsAreExact) {
  const MultiPatch shell = refined_shell();
  std::mt19937 rng(80);
  for (const std::string extension : {".step", ".brep"}) {
    const std::string path = temporary("shell" + extension);
    // five faces: the pole (a collapsed face) is left out
    EXPECT_EQ(export_cad(shell, path), 5);
    const ImportedSurfaces imported = import_cad(path);
    ASSERT_EQ(imported.surfaces.size(), 5u) << extension;
    EXPECT_TRUE(imported.skipped.empty());
    for (const PatchSide& side : free_sides(shell)) {
      if (side.side == Side::u_max)
        continue;
      const NurbsPatch face = boundary(shell.patches[0], side.side);
      double best = 1e300;
      for (const NurbsPatch& s : imported.surfaces)
        if (s.n_control_points() == face.n_control_points() &&
            s.knot_vector(0).degree() == face.degree(0))
          best = std::min(best, distance(face, s, rng));
      EXPECT_LT(best, 1e-10) << extension << " " << side_name(side.side);
    }
    std::filesystem::remove(path);
  }
}

TEST(GmshCad, RecoveredSurfacesMatchGmshsOwnEvaluation) {
  std::mt19937 rng(81);
  MultiPatch model;
  // two random patches and a closed one (a full cylinder, which OpenCASCADE reads back as a
  // periodic B-spline surface)
  const MultiPatch ring =
      cylindrical_shell_sector({0, 0, 0}, 1.0, {0.2}, 2 * std::numbers::pi, 1.0);
  model.patches = {test::random_patch(rng, 2), test::random_patch(rng, 2, false),
                   boundary(refine_uniformly(ring.patches[0], 0, 3), Side::v_max)};
  const std::string path = temporary("random.step");
  export_cad(model, path);
  const ImportedSurfaces imported = import_cad(path);
  ASSERT_EQ(imported.surfaces.size(), 3u);
  const GmshSession session;
  gmsh::vectorpair entities;
  {
    const QuietStdout quiet;
    gmsh::model::occ::importShapes(path, entities);
  }
  gmsh::model::occ::synchronize();
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  ASSERT_EQ(surfaces.size(), 3u);
  for (const auto& [dim, tag] : surfaces) {
    std::vector<double> lo, hi;
    gmsh::model::getParametrizationBounds(dim, tag, lo, hi);
    std::vector<double> parameters;
    for (int q = 0; q < 100; ++q) {
      const ParametricPoint t = test::random_point(rng);
      parameters.push_back(lo[0] + t[0] * (hi[0] - lo[0]));
      parameters.push_back(lo[1] + t[1] * (hi[1] - lo[1]));
    }
    std::vector<double> points;
    gmsh::model::getValue(dim, tag, parameters, points);
    double best = 1e300;
    for (const NurbsPatch& s : imported.surfaces) {
      double worst = 0.0;
      for (int q = 0; q < 100; ++q) {
        const Eigen::Vector3d x = evaluate(s, {parameters[2 * q], parameters[2 * q + 1], 0});
        worst = std::max(
            worst,
            (x - Eigen::Vector3d(points[3 * q], points[3 * q + 1], points[3 * q + 2])).norm());
      }
      best = std::min(best, worst);
    }
    EXPECT_LT(best, 1e-10) << "surface " << tag;
  }
  // ... and equal the exported ones.
  for (const NurbsPatch& original : model.patches) {
    double best = 1e300;
    for (const NurbsPatch& s : imported.surfaces)
      if (s.n_control_points() == original.n_control_points())
        best = std::min(best, distance(original, s, rng));
    EXPECT_LT(best, 1e-10);
  }
  std::filesystem::remove(path);
}

TEST(BrepSurfaces, SkipsOtherKindsAndReadsTrimmedBSplines) {
  const std::string text = "CASCADE Topology V1\nSurfaces 4\n"
                           "1 0 0 0 0 0 1 1 0 -0 -0 1 0\n"     // plane
                           "2 0 0 0 0 0 1 1 0 -0 -0 1 0 0.5\n" // cylinder
                           "10 0 1 0 1\n9 0 0 0 0 1 1 2 2 2 2 0 0 0  0 1 0 \n"
                           "1 0 0  1 1 1 \n\n0 2\n1 2\n\n0 2\n1 2\n"  // trimmed B-spline
                           "8 0 0 1 1 0 0 0  0 1 0 \n1 0 0  1 1 0 \n" // Bezier
                           "\nTriangulations 0\n";
  const BrepSurfaces parsed = parse_brep_surfaces(text, "synthetic.brep");
  ASSERT_EQ(parsed.surfaces.size(), 2u);
  EXPECT_EQ(parsed.record, (std::vector<int>{3, 4}));
  ASSERT_EQ(parsed.skipped.size(), 2u);
  EXPECT_NE(parsed.skipped[0].find("plane"), std::string::npos);
  // poles (u outer, v inner) (0,0,0) (0,1,0) / (1,0,0) (1,1,1): the bilinear patch z = u v
  EXPECT_NEAR(evaluate(parsed.surfaces[0], {0.5, 0.5, 0}).z(), 0.25, test::tight_round_off);
  EXPECT_NEAR(evaluate(parsed.surfaces[0], {1.0, 0.0, 0}).x(), 1.0, test::tight_round_off);
  EXPECT_THROW(parse_brep_surfaces("x\nSurfaces 1\n42 1 2 3\n", "bad.brep"), Error);
}

TEST(BrepSurfaces, PeriodicSurfacesAreClampedExactly) {
  // A uniform periodic quadratic in u (C1 everywhere, 4 poles at the corners of a square),
  // linear in v (z = 0 .. 1), as OpenCASCADE writes a closed surface read from STEP: at each
  // knot the curve passes through the midpoint of two consecutive poles, and it closes C1.
  std::string text = "CASCADE Topology V1\nSurfaces 1\n9 0 0 1 0 2 1 4 2 5 2\n";
  const double corners[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  for (const auto& c : corners)
    for (int z = 0; z < 2; ++z)
      text += std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(z) + " ";
  text += "\n0 1\n1 1\n2 1\n3 1\n4 1\n\n0 2\n1 2\n";
  const BrepSurfaces parsed = parse_brep_surfaces(text, "periodic.brep");
  ASSERT_EQ(parsed.surfaces.size(), 1u);
  const NurbsPatch& s = parsed.surfaces[0];
  EXPECT_EQ(s.knot_vector(0).first(), 0.0);
  EXPECT_EQ(s.knot_vector(0).last(), 4.0);
  std::vector<Eigen::Vector3d> at_knots;
  for (int k = 0; k < 4; ++k)
    at_knots.push_back(evaluate(s, {double(k), 0.5, 0}));
  for (const Eigen::Vector3d& x : at_knots) { // a midpoint of the square's sides, z = 0.5
    EXPECT_NEAR(std::abs(x.x()) + std::abs(x.y()), 1.0, test::tight_round_off) << x.transpose();
    EXPECT_NEAR(x.x() * x.y(), 0.0, test::tight_round_off) << x.transpose();
    EXPECT_NEAR(x.z(), 0.5, test::tight_round_off);
  }
  for (int k = 1; k < 4; ++k) // consecutive knots: neighbouring midpoints
    EXPECT_NEAR((at_knots[k] - at_knots[k - 1]).norm(), std::sqrt(2.0), test::tight_round_off);
  // closed, with the same tangent on both sides of the seam
  const PatchDerivatives start = evaluate_derivatives(s, {0.0, 0.3, 0}, 1);
  const PatchDerivatives end = evaluate_derivatives(s, {4.0, 0.3, 0}, 1);
  EXPECT_LT((start.point - end.point).norm(), test::tight_round_off);
  EXPECT_LT((start.first.col(0) - end.first.col(0)).norm(), 1e-12);
  // inconsistent multiplicities (they must sum to the pole count) are an error
  text.replace(text.find("\n4 1\n"), 5, "\n4 2\n");
  EXPECT_THROW(parse_brep_surfaces(text, "periodic.brep"), Error);
}

TEST(Thicken, PlanarSurfaceIsExact) {
  const NurbsPatch plane = boundary(box({0, 0, 0}, {2, 3, 1}).patches[0], Side::w_max);
  const NurbsPatch slab = thicken(refine_uniformly(plane, 0, 3), 0.5);
  EXPECT_NEAR(measure(slab, 2), 2 * 3 * 0.5, test::quadrature_measure);
  EXPECT_NEAR(evaluate(slab, {0.3, 0.3, 1.0}).z(), 1.5, test::tight_round_off); // normal +z
}

TEST(Thicken, CurvedSurfaceConverges) {
  // The outer sphere octant thickened by 0.1 approaches the shell between r = 1 and 1.1.
  const MultiPatch shell = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
  NurbsPatch outer = boundary(shell.patches[0], Side::w_max);
  const double exact = std::numbers::pi / 6 * (1.331 - 1.0);
  // The offset at Greville points is second-order accurate: the volume error falls like h^2
  // (rate at least 0.9 of 2 once asymptotic).
  std::vector<double> errors;
  for (int n : {2, 4, 8, 16}) {
    NurbsPatch s = outer;
    for (int d = 0; d < 2; ++d)
      s = refine_uniformly(s, d, n);
    errors.push_back(std::abs(measure(thicken(s, 0.1), 8) - exact));
  }
  for (std::size_t k = 1; k < errors.size(); ++k)
    EXPECT_LT(errors[k], errors[k - 1]);
  EXPECT_GT(std::log2(errors[2] / errors[3]), 1.8);
}
