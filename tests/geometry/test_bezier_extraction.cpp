#include "geometry/bezier_extraction.hpp"
#include "geometry/bspline_basis.hpp"
#include "support/random_patches.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>

using namespace mortise;

TEST(BezierExtraction, ReproducesBSplineFunctions1D) {
  std::mt19937 rng(20);
  for (int p = 1; p <= 5; ++p) {
    const KnotVector kv = test::random_knot_vector(rng, p, 6);
    const BezierExtraction1D ext = bezier_extraction(kv);
    ASSERT_EQ(ext.n_elements(), kv.n_elements());
    for (int e = 0; e < ext.n_elements(); ++e) {
      const double a = ext.breakpoints[e], b = ext.breakpoints[e + 1];
      for (double t : {0.0, 0.13, 0.5, 0.77, 1.0}) {
        const double u = a + (b - a) * t;
        Eigen::MatrixXd N(1, p + 1), B(1, p + 1);
        bspline_basis_derivatives(kv, kv.element_spans()[e], u, 0, N);
        bernstein_derivatives(p, t, 0, B);
        const Eigen::VectorXd extracted = ext.operators[e] * B.row(0).transpose();
        EXPECT_LT((extracted - N.row(0).transpose()).cwiseAbs().maxCoeff(), test::extraction);
      }
    }
  }
}

TEST(BezierExtraction, ReproducesNurbsPatchPoints) {
  std::mt19937 rng(21);
  for (int dim = 1; dim <= 3; ++dim)
    for (int trial = 0; trial < 5; ++trial) {
      const NurbsPatch patch = test::random_patch(rng, dim);
      const BezierExtraction ext = bezier_extraction(patch);
      ASSERT_EQ(ext.n_elements(), patch.n_elements());
      const HomogeneousNet pw = patch.homogeneous();
      for (int e = 0; e < ext.n_elements(); ++e) {
        const HomogeneousNet Q = element_bezier_points(patch, pw, ext, e);
        const std::array<int, 3> idx = ext.element_index(e);
        const ParametricPoint t = test::random_point(rng);
        ParametricPoint xi{0, 0, 0};
        Eigen::VectorXd bernstein = Eigen::VectorXd::Ones(1);
        for (int d = 0; d < dim; ++d) {
          const BezierExtraction1D& ed = ext.directions[d];
          xi[d] =
              ed.breakpoints[idx[d]] + t[d] * (ed.breakpoints[idx[d] + 1] - ed.breakpoints[idx[d]]);
          Eigen::MatrixXd B(1, ed.degree + 1);
          bernstein_derivatives(ed.degree, t[d], 0, B);
          Eigen::VectorXd next(bernstein.size() * B.cols());
          for (int j = 0; j < B.cols(); ++j)
            next.segment(j * bernstein.size(), bernstein.size()) = B(0, j) * bernstein;
          bernstein = next;
        }
        const Eigen::Vector4d h = Q.transpose() * bernstein;
        const Eigen::Vector3d x = h.head<3>() / h[3];
        EXPECT_LT((x - evaluate(patch, xi)).norm(), test::extraction * 10);
      }
    }
}
