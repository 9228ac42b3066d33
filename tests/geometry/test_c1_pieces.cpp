#include "geometry/c1_pieces.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace mortise;

TEST(C1Pieces, ARationalSurfaceCutAtItsC0LineIsTheSameSurfacePieceByPiece) {
  // Degree 2 in u with the knot 0.5 doubled (C0 there) and a simple knot at 0.25 (C1), degree 1
  // in v with a simple interior knot (C0 in a linear direction): 2 x 2 pieces (4 and 3 x 2
  // control points), whose maps, control points and weights are the surface's.
  const KnotVector u(2, {0, 0, 0, 0.25, 0.5, 0.5, 1, 1, 1});
  const KnotVector v(1, {0, 0, 0.5, 1, 1});
  const int nu = u.n_basis(), nv = v.n_basis();
  ControlNet points(nu * nv, 3);
  Eigen::VectorXd weights(nu * nv);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = i + nu * j;
      points.row(a) << i, j, std::sin(1.0 + i + 2.0 * j);
      weights[a] = 1.0 + 0.1 * ((i + j) % 3);
    }
  const NurbsPatch surface({u, v}, points, weights);
  const auto pieces = c1_pieces(surface);
  ASSERT_EQ(pieces.size(), 4u);
  const double u_range[2][2] = {{0.0, 0.5}, {0.5, 1.0}}, v_range[2][2] = {{0.0, 0.5}, {0.5, 1.0}};
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const auto& [piece, indices] = pieces[k];
    ASSERT_EQ(static_cast<int>(indices.size()), piece.n_control_points());
    for (std::size_t a = 0; a < indices.size(); ++a) {
      EXPECT_EQ(piece.control_points().row(a), surface.control_points().row(indices[a]));
      EXPECT_EQ(piece.weights()[a], surface.weights()[indices[a]]);
    }
    const double* ur = u_range[k % 2];
    const double* vr = v_range[k / 2];
    EXPECT_EQ(piece.knot_vector(0).first(), ur[0]);
    EXPECT_EQ(piece.knot_vector(0).last(), ur[1]);
    for (int q = 0; q <= 4; ++q)
      for (int r = 0; r <= 4; ++r) {
        const ParametricPoint xi{ur[0] + (ur[1] - ur[0]) * q / 4.0,
                                 vr[0] + (vr[1] - vr[0]) * r / 4.0, 0.0};
        EXPECT_LT((evaluate(piece, xi) - evaluate(surface, xi)).norm(), 1e-14)
            << "piece " << k << " at (" << xi[0] << ", " << xi[1] << ")";
      }
  }
}
