#include "contact/closest_point_projection.hpp"
#include "geometry/constructors.hpp"
#include "geometry/refinement.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

using namespace mortise;

namespace {

/// The outer unit sphere octant (x, y >= 0, z <= 0), refined so that projection crosses elements.
NurbsPatch sphere_octant() {
  NurbsPatch s = boundary(spherical_shell_octant({0, 0, 0}, 0.8, 1.0).patches[0], Side::w_max);
  s = refine(s, 0, 1, uniform_split_knots(s.knot_vector(0), 3));
  return refine_uniformly(s, 1, 4);
}

} // namespace

TEST(ClosestPointProjection, SphereAgainstTheExactAnswer) {
  const NurbsPatch sphere = sphere_octant();
  std::mt19937 rng(110);
  std::uniform_real_distribution<double> angle(0.1, 1.45), radius(0.85, 1.2);
  for (int q = 0; q < 200; ++q) {
    // a point in the octant's cone, away from the pole and the domain's edges
    const double theta = angle(rng), phi = angle(rng), r = radius(rng);
    const Eigen::Vector3d direction(std::cos(theta) * std::cos(phi),
                                    std::cos(theta) * std::sin(phi), -std::sin(theta));
    const Eigen::Vector3d x_s = r * direction;
    const Projection p = closest_point_projection(sphere, x_s);
    ASSERT_EQ(p.status, Projection::Status::converged) << x_s.transpose();
    EXPECT_LT((p.frame.point - direction).norm(), test::round_off);
    EXPECT_NEAR(p.gap, r - 1.0, test::round_off); // outward normal: positive outside
    EXPECT_LT((p.frame.normal - direction).norm(), 1e-12);
    // sphere: x_,ab . n = -m_ab / R
    EXPECT_LT((p.frame.curvature + p.frame.metric).norm(), 1e-10 * p.frame.metric.norm());
    EXPECT_LT((p.frame.inverse_metric * p.frame.metric - Eigen::Matrix2d::Identity()).norm(),
              1e-12);
  }
}

TEST(ClosestPointProjection, CylinderAgainstTheExactAnswer) {
  // outer surface of a half tube of radius 0.5 about the y axis through (0, 0, 0.5)
  const MultiPatch die = cylindrical_shell_sector({0, 0, 0.5}, 0.4, {0.1}, std::numbers::pi, 0.6);
  NurbsPatch outer = boundary(die.patches[0], Side::v_max);
  outer = refine_uniformly(elevate_degree(outer, 1, 1), 0, 3);
  std::mt19937 rng(111);
  std::uniform_real_distribution<double> angle(-2.9, -0.25), y(-0.25, 0.25), r(0.3, 0.8);
  for (int q = 0; q < 200; ++q) {
    const double a = angle(rng), radius = r(rng);
    const Eigen::Vector3d x_s(radius * std::cos(a), y(rng), 0.5 + radius * std::sin(a));
    const Projection p = closest_point_projection(outer, x_s);
    ASSERT_EQ(p.status, Projection::Status::converged);
    const Eigen::Vector3d exact(0.5 * std::cos(a), x_s.y(), 0.5 + 0.5 * std::sin(a));
    EXPECT_LT((p.frame.point - exact).norm(), test::round_off);
    EXPECT_NEAR(std::abs(p.gap), std::abs(radius - 0.5), test::round_off);
    // principal curvatures of the cylinder: 1 / R along the arc, 0 along the axis
    const Eigen::Matrix2d shape = p.frame.inverse_metric * p.frame.curvature;
    const Eigen::Vector2d k = shape.eigenvalues().real();
    EXPECT_NEAR(std::max(std::abs(k[0]), std::abs(k[1])), 2.0, 1e-9);
    EXPECT_NEAR(std::min(std::abs(k[0]), std::abs(k[1])), 0.0, 1e-9);
  }
}

TEST(ClosestPointProjection, PointsNearTheBoundaryAndOutsideTheMaster) {
  const NurbsPatch sphere = sphere_octant();
  // Just inside the edge phi = 0 (the xz-plane): still converged, on the sphere.
  const Eigen::Vector3d near_edge = 1.1 * Eigen::Vector3d(0.6, 1e-9, -0.8);
  const Projection inside = closest_point_projection(sphere, near_edge);
  EXPECT_EQ(inside.status, Projection::Status::converged);
  EXPECT_NEAR(inside.gap, near_edge.norm() - 1.0, test::round_off);
  // Beyond the edge (y < 0): the closest point of the patch is on its boundary and f points out.
  const Projection outside = closest_point_projection(sphere, Eigen::Vector3d(0.6, -0.3, -0.8));
  EXPECT_EQ(outside.status, Projection::Status::outside);
  EXPECT_NEAR(outside.frame.point.y(), 0.0, test::tight_round_off);
  // Far away: still a defined answer, never a silent wrong one.
  const Projection far = closest_point_projection(sphere, Eigen::Vector3d(5, 5, -5));
  EXPECT_NE(far.status, Projection::Status::failed);
}

TEST(ClosestPointProjection, RigidPlane) {
  const RigidPlane plane{{0, 0, -1}, {0, 0, 1}};
  const Projection p = closest_point_projection(plane, {0.3, -0.2, -0.95});
  EXPECT_EQ(p.status, Projection::Status::converged);
  EXPECT_NEAR(p.gap, 0.05, test::tight_round_off);
  EXPECT_LT((p.frame.point - Eigen::Vector3d(0.3, -0.2, -1)).norm(), test::tight_round_off);
  EXPECT_LT((p.frame.tangents.col(0).cross(p.frame.tangents.col(1)) - plane.normal).norm(),
            test::tight_round_off);
}

TEST(ClosestPointProjection, PointsBesideANarrowMasterEndOnItsEdgeWithoutFailing) {
  // A narrow cylinder (|y| <= 0.075, axis y): points beside it project onto its edge y = 0.075,
  // as "outside", with the arc parameter of the closest edge point (Newton along the edge only).
  MultiPatch c = cylindrical_shell_sector({0, 0, 0}, 0.8, {0.2}, 1.6, 0.15);
  c.patches[0] = refine_uniformly(refine_uniformly(c.patches[0], 0, 8), 2, 4);
  const NurbsPatch outer = boundary(c.patches[0], Side::v_max); // (y, arc) parameters
  for (double y = 0.08; y <= 0.3; y += 0.01)
    for (double x = -0.3; x <= 0.3; x += 0.05) {
      const Projection p = closest_point_projection(outer, Eigen::Vector3d(x, y, -0.99));
      ASSERT_EQ(p.status, Projection::Status::outside) << x << ", " << y;
      EXPECT_EQ(p.xi[0], 1.0);
      // the closest point of the edge circle (radius 1 in the plane y = 0.075) lies on the ray
      // from the axis through (x, -0.99)
      const Eigen::Vector3d expected = Eigen::Vector3d(x, 0, -0.99).normalized();
      EXPECT_NEAR(p.frame.point.x(), expected.x(), 1e-12);
      EXPECT_NEAR(p.frame.point.z(), expected.z(), 1e-12);
      EXPECT_NEAR(p.frame.point.y(), 0.075, 1e-12);
    }
}
