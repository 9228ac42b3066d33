#include "contact/closest_point_projection.hpp"
#include "contact/contact_search.hpp"
#include "geometry/constructors.hpp"
#include "geometry/refinement.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace mortise;

TEST(ContactSearch, CandidatesEqualBruteForceAndContainTheProjection) {
  NurbsPatch sphere = boundary(spherical_shell_octant({0, 0, 0}, 0.8, 1.0).patches[0], Side::w_max);
  sphere = refine_uniformly(refine_uniformly(sphere, 0, 8), 1, 8);
  const double margin = 0.05;
  const MasterFacets facets = master_facets(sphere, margin);
  ASSERT_EQ(facets.boxes.size(), 64u);
  const BoundingVolumeHierarchy bvh(facets.boxes);
  std::mt19937 rng(120);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int hits = 0;
  for (int q = 0; q < 500; ++q) {
    const ParametricPoint xi{unit(rng), unit(rng), 0};
    // a point within the margin off the surface
    const Eigen::Vector3d x = evaluate(sphere, xi) * (1.0 + 0.04 * (2 * unit(rng) - 1));
    const std::vector<int> found = bvh.candidates(x);
    std::vector<int> brute;
    for (int f = 0; f < static_cast<int>(facets.boxes.size()); ++f)
      if (facets.boxes[f].contains(x))
        brute.push_back(f);
    EXPECT_EQ(found, brute);
    // the facet that holds the closest point is among the candidates
    const Projection p = closest_point_projection(sphere, x);
    ASSERT_EQ(p.status, Projection::Status::converged);
    bool holds = false;
    for (const int f : found) {
      const auto& b = facets.parameter_boxes[f];
      holds = holds || (b[0] <= p.xi[0] && p.xi[0] <= b[1] && b[2] <= p.xi[1] && p.xi[1] <= b[3]);
    }
    EXPECT_TRUE(holds);
    hits += !found.empty();
  }
  EXPECT_EQ(hits, 500);
  // far from the master: no candidates at all
  EXPECT_TRUE(bvh.candidates(Eigen::Vector3d(3, 3, 3)).empty());
  AxisAlignedBox far;
  far.lo = Eigen::Vector3d(2, 2, 2);
  far.hi = Eigen::Vector3d(3, 3, 3);
  EXPECT_TRUE(bvh.candidates(far).empty());
}

TEST(ContactSearch, ARefittedHierarchyFindsWhatANewOneFinds) {
  // The sphere's facets, then the surface bent and stretched: its boxes updated with the
  // extraction kept and the tree refitted answer every query like a tree built anew.
  NurbsPatch sphere = boundary(spherical_shell_octant({0, 0, 0}, 0.8, 1.0).patches[0], Side::w_max);
  sphere = refine_uniformly(refine_uniformly(sphere, 0, 8), 1, 8);
  const double margin = 0.05;
  MasterFacets facets = master_facets(sphere, margin);
  BoundingVolumeHierarchy refitted(facets.boxes);
  ControlNet moved = sphere.control_points();
  for (int a = 0; a < moved.rows(); ++a) {
    const Eigen::Vector3d X = moved.row(a).transpose();
    moved.row(a) =
        Eigen::Vector3d(1.5 * X.x() + 0.3 * X.y() * X.y(), X.y(), X.z() - 0.4 * X.x()).transpose();
  }
  const NurbsPatch bent(sphere.knot_vectors(), moved, sphere.weights());
  update_facet_boxes(facets, bent, margin);
  refitted.refit(facets.boxes);
  const MasterFacets fresh = master_facets(bent, margin);
  const BoundingVolumeHierarchy built(fresh.boxes);
  ASSERT_EQ(facets.boxes.size(), fresh.boxes.size());
  for (std::size_t f = 0; f < fresh.boxes.size(); ++f) {
    EXPECT_EQ(facets.boxes[f].lo, fresh.boxes[f].lo);
    EXPECT_EQ(facets.boxes[f].hi, fresh.boxes[f].hi);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int hits = 0;
  for (int q = 0; q < 500; ++q) {
    const ParametricPoint xi{unit(rng), unit(rng), 0};
    const Eigen::Vector3d x =
        evaluate(bent, xi) + 0.04 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const std::vector<int> found = refitted.candidates(x);
    EXPECT_EQ(found, built.candidates(x));
    hits += !found.empty();
  }
  EXPECT_EQ(hits, 500); // (the bent surface's points are found: the old boxes would miss many)
  AxisAlignedBox far;
  far.lo = Eigen::Vector3d(4, 4, 4);
  far.hi = Eigen::Vector3d(5, 5, 5);
  EXPECT_TRUE(refitted.candidates(far).empty());
}
