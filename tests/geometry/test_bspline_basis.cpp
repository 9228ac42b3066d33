#include "geometry/bspline_basis.hpp"
#include "geometry/nurbs_patch.hpp"
#include "support/random_patches.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>

using namespace mortise;

namespace {
Eigen::MatrixXd derivatives_at(const KnotVector& kv, double u, int n) {
  Eigen::MatrixXd d(n + 1, kv.degree() + 1);
  bspline_basis_derivatives(kv, kv.find_span(u), u, n, d);
  return d;
}
} // namespace

TEST(BSplineBasis, PartitionOfUnityAndNonNegativity) {
  std::mt19937 rng(1);
  for (int p = 0; p <= 6; ++p) {
    const KnotVector kv = test::random_knot_vector(rng, p, 5);
    for (int q = 0; q <= 100; ++q) {
      const double u = q / 100.0;
      Eigen::VectorXd N(p + 1);
      bspline_basis_values(kv, kv.find_span(u), u, N.data());
      EXPECT_NEAR(N.sum(), 1.0, test::tight_round_off);
      EXPECT_GE(N.minCoeff(), 0.0);
      const Eigen::MatrixXd d = derivatives_at(kv, u, 3);
      EXPECT_LT((d.row(0).transpose() - N).norm(), test::tight_round_off);
      for (int k = 1; k <= 3; ++k) // derivatives of a partition of unity sum to zero
        EXPECT_NEAR(d.row(k).sum(), 0.0, 1e-9 * (1.0 + d.row(k).cwiseAbs().sum()));
    }
  }
}

TEST(BSplineBasis, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(2);
  const double h = 1e-6;
  for (int p = 1; p <= 5; ++p) {
    const KnotVector kv = KnotVector(p, [&] {
      std::vector<double> k(p + 1, 0.0);
      for (double u : {0.2, 0.45, 0.7})
        k.push_back(u);
      k.insert(k.end(), p + 1, 1.0);
      return k;
    }());
    for (double u : {0.1, 0.3, 0.55, 0.9}) {
      const int span = kv.find_span(u);
      Eigen::MatrixXd d(3, p + 1), dp(3, p + 1), dm(3, p + 1);
      bspline_basis_derivatives(kv, span, u, 2, d);
      bspline_basis_derivatives(kv, span, u + h, 2, dp); // same span: the points avoid knots
      bspline_basis_derivatives(kv, span, u - h, 2, dm);
      for (int k = 0; k < 2; ++k) {
        const Eigen::VectorXd fd = (dp.row(k) - dm.row(k)).transpose() / (2 * h);
        EXPECT_LT((fd - d.row(k + 1).transpose()).norm(),
                  test::finite_difference * (1.0 + d.row(k + 1).norm()))
            << "p = " << p << " u = " << u << " order " << k + 1;
      }
    }
  }
}

TEST(BSplineBasis, BernsteinValues) {
  Eigen::MatrixXd d(2, 4);
  bernstein_derivatives(3, 0.25, 1, d);
  const double t = 0.25, s = 0.75;
  EXPECT_NEAR(d(0, 0), s * s * s, test::tight_round_off);
  EXPECT_NEAR(d(0, 1), 3 * t * s * s, test::tight_round_off);
  EXPECT_NEAR(d(0, 2), 3 * t * t * s, test::tight_round_off);
  EXPECT_NEAR(d(0, 3), t * t * t, test::tight_round_off);
  EXPECT_NEAR(d(1, 0), -3 * s * s, test::tight_round_off);
}

TEST(NurbsBasis, PartitionOfUnityNonNegativityAndDerivatives) {
  std::mt19937 rng(3);
  const double h = 1e-5;
  for (int dim = 1; dim <= 3; ++dim)
    for (int trial = 0; trial < 10; ++trial) {
      const NurbsPatch patch = test::random_patch(rng, dim);
      for (int q = 0; q < 10; ++q) {
        const ParametricPoint xi = test::random_point(rng);
        const NurbsBasisValues R = nurbs_basis(patch, xi, 2);
        EXPECT_NEAR(R.values.sum(), 1.0, test::tight_round_off);
        EXPECT_GE(R.values.minCoeff(), 0.0);
        for (int d = 0; d < dim; ++d) {
          EXPECT_NEAR(R.first.col(d).sum(), 0.0, 1e-10 * (1 + R.first.col(d).cwiseAbs().sum()));
          // Central differences of values and first derivatives. The random point may be near a
          // knot: evaluate on the same span by skipping points too close to one.
          ParametricPoint xp = xi, xm = xi;
          xp[d] += h;
          xm[d] -= h;
          bool near_knot = xm[d] < 0 || xp[d] > 1;
          for (double u : patch.knot_vector(d).knots())
            near_knot = near_knot || std::abs(u - xi[d]) < 2 * h;
          if (near_knot)
            continue;
          const NurbsBasisValues Rp = nurbs_basis(patch, xp, 1);
          const NurbsBasisValues Rm = nurbs_basis(patch, xm, 1);
          ASSERT_EQ(Rp.indices, R.indices);
          const Eigen::VectorXd fd = (Rp.values - Rm.values) / (2 * h);
          EXPECT_LT((fd - R.first.col(d)).norm(),
                    test::finite_difference * (1.0 + R.first.col(d).norm()));
          for (int e = 0; e < dim; ++e) {
            const Eigen::VectorXd fd2 = (Rp.first.col(e) - Rm.first.col(e)) / (2 * h);
            EXPECT_LT((fd2 - R.second.col(d * dim + e)).norm(),
                      1e-5 * (1.0 + R.second.col(d * dim + e).norm()));
          }
        }
      }
    }
}
