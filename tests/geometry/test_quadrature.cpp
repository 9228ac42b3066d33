#include "geometry/quadrature.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace mortise;

TEST(Quadrature, GaussLegendreExactOnPolynomials) {
  for (int n = 1; n <= 20; ++n) {
    const QuadratureRule rule = gauss_legendre(n);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double sum = 0.0;
      for (int q = 0; q < n; ++q)
        sum += rule.weights[q] * std::pow(rule.points[q], k);
      EXPECT_NEAR(sum, 1.0 / (k + 1), 1e-14) << "n = " << n << " k = " << k;
    }
    // and not exact one degree higher (for n < 8 the error is far above round-off)
    if (n < 8) {
      double sum = 0.0;
      for (int q = 0; q < n; ++q)
        sum += rule.weights[q] * std::pow(rule.points[q], 2 * n);
      EXPECT_GT(std::abs(sum - 1.0 / (2 * n + 1)), 1e-12);
    }
  }
}

TEST(Quadrature, GaussLobattoExactOnPolynomials) {
  for (int n = 2; n <= 12; ++n) {
    const QuadratureRule rule = gauss_lobatto(n);
    EXPECT_EQ(rule.points.front(), 0.0);
    EXPECT_EQ(rule.points.back(), 1.0);
    for (int k = 0; k <= 2 * n - 3; ++k) {
      double sum = 0.0;
      for (int q = 0; q < n; ++q)
        sum += rule.weights[q] * std::pow(rule.points[q], k);
      EXPECT_NEAR(sum, 1.0 / (k + 1), 1e-14) << "n = " << n << " k = " << k;
    }
  }
}
