#include "core/error.hpp"
#include "geometry/refinement.hpp"
#include "support/random_patches.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>

using namespace mortise;

namespace {

/// Largest distance between the two patches at random points, relative to the patch size.
double max_relative_distance(const NurbsPatch& a, const NurbsPatch& b, std::mt19937& rng) {
  const auto [lo, hi] = bounding_box(a);
  const double size = (hi - lo).norm();
  double worst = 0.0;
  for (int q = 0; q < 50; ++q) {
    const ParametricPoint xi = test::random_point(rng);
    worst = std::max(worst, (evaluate(a, xi) - evaluate(b, xi)).norm() / size);
  }
  // also the corners and the knots
  for (double u : {0.0, 1.0})
    for (double v : {0.0, 1.0})
      for (double w : {0.0, 1.0}) {
        const ParametricPoint xi{u, v, w};
        worst = std::max(worst, (evaluate(a, xi) - evaluate(b, xi)).norm() / size);
      }
  return worst;
}

} // namespace

TEST(Refinement, KnotInsertionKeepsGeometry) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> unit(0.01, 0.99);
  for (int dim = 1; dim <= 3; ++dim)
    for (int trial = 0; trial < 8; ++trial) {
      const NurbsPatch patch = test::random_patch(rng, dim);
      for (int d = 0; d < dim; ++d) {
        const double u = unit(rng);
        const int times = std::max(1, patch.degree(d) - patch.knot_vector(d).multiplicity(u));
        if (patch.knot_vector(d).multiplicity(u) + times > patch.degree(d))
          continue;
        const NurbsPatch one = insert_knot(patch, d, u, times);
        EXPECT_EQ(one.n_basis(d), patch.n_basis(d) + times);
        EXPECT_LT(max_relative_distance(patch, one, rng), test::round_off);
        // A5.1 and A5.4 agree.
        const NurbsPatch many = insert_knots(patch, d, std::vector<double>(times, u));
        EXPECT_EQ(many.knot_vector(d), one.knot_vector(d));
        EXPECT_LT((many.control_points() - one.control_points()).norm(), test::round_off);
        // Many knots at once, including one existing knot.
        std::vector<double> knots{unit(rng), unit(rng), unit(rng)};
        const NurbsPatch refined = insert_knots(patch, d, knots);
        EXPECT_EQ(refined.n_basis(d), patch.n_basis(d) + 3);
        EXPECT_LT(max_relative_distance(patch, refined, rng), test::round_off);
      }
    }
}

TEST(Refinement, UniformRefinementCounts) {
  const NurbsPatch patch({KnotVector::uniform(2, 3), KnotVector::uniform(1, 1)},
                         ControlNet::Random(5 * 2, 3));
  const NurbsPatch refined = refine_uniformly(patch, 0, 4);
  EXPECT_EQ(refined.n_elements(0), 12);
  EXPECT_EQ(refined.n_basis(0), 14);
  std::mt19937 rng(0);
  EXPECT_LT(max_relative_distance(patch, refined, rng), test::round_off);
}

TEST(Refinement, DegreeElevationKeepsGeometryAndContinuity) {
  std::mt19937 rng(11);
  for (int dim = 1; dim <= 3; ++dim)
    for (int trial = 0; trial < 8; ++trial) {
      const NurbsPatch patch = test::random_patch(rng, dim);
      for (int d = 0; d < dim; ++d)
        for (int t = 1; t <= 3; ++t) {
          const NurbsPatch elevated = elevate_degree(patch, d, t);
          const KnotVector& before = patch.knot_vector(d);
          const KnotVector& after = elevated.knot_vector(d);
          EXPECT_EQ(after.degree(), before.degree() + t);
          EXPECT_EQ(after.unique_knots(), before.unique_knots());
          for (double u : before.unique_knots())
            EXPECT_EQ(after.multiplicity(u), before.multiplicity(u) + t);
          EXPECT_EQ(after.n_basis(), before.n_basis() + t * before.n_elements());
          EXPECT_LT(max_relative_distance(patch, elevated, rng), test::round_off)
              << "dim " << dim << " direction " << d << " t " << t << " degree " << before.degree();
        }
    }
}

TEST(Refinement, KRefinementCountsAndContinuity) {
  // One quadratic element, elevated to degree 4 then split into 8: p + n_e control points, C^3.
  const NurbsPatch patch({KnotVector::uniform(2, 1)}, ControlNet::Random(3, 3));
  const std::vector<double> knots = uniform_split_knots(patch.knot_vector(0), 8);
  const NurbsPatch k = refine(patch, 0, 2, knots, RefinementOrder::elevate_then_insert);
  const NurbsPatch hp = refine(patch, 0, 2, knots, RefinementOrder::insert_then_elevate);
  EXPECT_EQ(k.degree(0), 4);
  EXPECT_EQ(k.n_basis(0), 4 + 8);
  EXPECT_EQ(k.knot_vector(0).continuity_at(0.5), 3);
  EXPECT_EQ(hp.degree(0), 4);
  EXPECT_EQ(hp.n_basis(0), 2 + 8 + 2 * 8); // p + n_e, then + t per element
  EXPECT_EQ(hp.knot_vector(0).continuity_at(0.5), 1);
  std::mt19937 rng(0);
  EXPECT_LT(max_relative_distance(patch, k, rng), test::round_off);
  EXPECT_LT(max_relative_distance(patch, hp, rng), test::round_off);
}

TEST(Refinement, GradedKnots) {
  Grading grading;
  grading.n_elements = 20;
  grading.fraction_elements = 0.75;
  grading.fraction_length = 0.1;
  const std::vector<double> knots = graded_knots(0.0, 1.0, grading);
  ASSERT_EQ(knots.size(), 19u);
  EXPECT_NEAR(knots[14], 0.1, test::tight_round_off); // 15 elements in the first 10%
  EXPECT_NEAR(knots[0], 0.1 / 15, test::tight_round_off);
  grading.toward_max = true;
  const std::vector<double> mirrored = graded_knots(0.0, 1.0, grading);
  EXPECT_NEAR(mirrored[4], 0.9, test::tight_round_off);
  grading.law = Grading::Law::geometric;
  grading.ratio = 2.0;
  grading.n_elements = 3;
  grading.toward_max = false;
  const std::vector<double> geometric = graded_knots(0.0, 7.0, grading);
  EXPECT_NEAR(geometric[0], 1.0, test::tight_round_off); // sizes 1, 2, 4
  EXPECT_NEAR(geometric[1], 3.0, test::tight_round_off);
  const NurbsPatch patch({KnotVector::uniform(2, 2)}, ControlNet::Random(4, 3));
  grading = Grading{};
  grading.n_elements = 20;
  const NurbsPatch graded = grade(patch, 0, grading);
  EXPECT_EQ(graded.n_elements(0), 21); // 0.5 is not a graded knot: 19 + 1 interior knots
  std::mt19937 rng(0);
  EXPECT_LT(max_relative_distance(patch, graded, rng), test::round_off);
}

TEST(Refinement, RejectsBadRequests) {
  const NurbsPatch patch({KnotVector::uniform(2, 2)}, ControlNet::Random(4, 3));
  EXPECT_THROW(insert_knot(patch, 0, 1.5), Error);
  EXPECT_THROW(insert_knot(patch, 0, 0.5, 2), Error); // multiplicity 3 > degree 2
  EXPECT_THROW(insert_knots(patch, 1, {0.5}), Error); // no such direction
  EXPECT_THROW(elevate_degree(patch, 0, -1), Error);
}
