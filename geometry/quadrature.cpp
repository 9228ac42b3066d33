#include "geometry/quadrature.hpp"

#include "core/error.hpp"

#include <cmath>
#include <numbers>

namespace mortise {
namespace {

/// Legendre polynomial P_n(x) and its derivative by the three-term recurrence.
std::pair<double, double> legendre(int n, double x) {
  double p0 = 1.0;
  double p1 = x;
  if (n == 0)
    return {1.0, 0.0};
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  const double derivative = n * (x * p1 - p0) / (x * x - 1.0);
  return {p1, derivative};
}

} // namespace

QuadratureRule gauss_legendre(int n) {
  MORTISE_CHECK(n >= 1 && n <= 64, "Gauss-Legendre rules have 1 to 64 points, asked for " << n);
  QuadratureRule rule;
  rule.points.resize(n);
  rule.weights.resize(n);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double derivative = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      const auto [value, dvalue] = legendre(n, x);
      derivative = dvalue;
      const double dx = value / dvalue;
      x -= dx;
      if (std::abs(dx) < 1e-16)
        break;
    }
    derivative = legendre(n, x).second;
    const double w = 2.0 / ((1.0 - x * x) * derivative * derivative);
    // map [-1, 1] to [0, 1]: x -> (1 + x) / 2, weights halve
    rule.points[i] = 0.5 * (1.0 - x);
    rule.points[n - 1 - i] = 0.5 * (1.0 + x);
    rule.weights[i] = rule.weights[n - 1 - i] = 0.5 * w;
  }
  return rule;
}

QuadratureRule gauss_lobatto(int n) {
  MORTISE_CHECK(n >= 2 && n <= 64, "Gauss-Lobatto rules have 2 to 64 points, asked for " << n);
  QuadratureRule rule;
  rule.points.resize(n);
  rule.weights.resize(n);
  const int N = n - 1;
  for (int i = 0; i <= N / 2; ++i) {
    // Chebyshev-Gauss-Lobatto initial guess, Newton on (1 - x^2) P'_N(x) = 0.
    double x = std::cos(std::numbers::pi * i / N);
    if (i > 0) {
      for (int iteration = 0; iteration < 100; ++iteration) {
        // P'_N and P''_N from the Legendre ODE: (1-x^2) P'' = 2x P' - N(N+1) P
        const auto [P, dP] = legendre(N, x);
        const double ddP = (2.0 * x * dP - N * (N + 1) * P) / (1.0 - x * x);
        const double dx = dP / ddP;
        x -= dx;
        if (std::abs(dx) < 1e-16)
          break;
      }
    }
    const double P = i == 0 ? 1.0 : legendre(N, x).first;
    const double w = 2.0 / (N * (N + 1) * P * P);
    rule.points[i] = 0.5 * (1.0 - x);
    rule.points[N - i] = 0.5 * (1.0 + x);
    rule.weights[i] = rule.weights[N - i] = 0.5 * w;
  }
  return rule;
}

double measure(const NurbsPatch& patch, int n_points) {
  const QuadratureRule rule = gauss_legendre(n_points);
  const int dim = patch.parametric_dimension();
  double total = 0.0;
  std::array<std::vector<double>, 3> breaks;
  for (int d = 0; d < 3; ++d)
    breaks[d] = d < dim ? patch.knot_vector(d).unique_knots() : std::vector<double>{0.0, 1.0};
  const std::array<int, 3> n_q{n_points, dim >= 2 ? n_points : 1, dim >= 3 ? n_points : 1};
  for (size_t e2 = 0; e2 + 1 < breaks[2].size(); ++e2)
    for (size_t e1 = 0; e1 + 1 < breaks[1].size(); ++e1)
      for (size_t e0 = 0; e0 + 1 < breaks[0].size(); ++e0) {
        const std::array<size_t, 3> e{e0, e1, e2};
        std::array<double, 3> lo;
        std::array<double, 3> h;
        for (int d = 0; d < 3; ++d) {
          lo[d] = breaks[d][e[d]];
          h[d] = d < dim ? breaks[d][e[d] + 1] - lo[d] : 1.0;
        }
        for (int k = 0; k < n_q[2]; ++k)
          for (int j = 0; j < n_q[1]; ++j)
            for (int i = 0; i < n_q[0]; ++i) {
              const std::array<int, 3> q{i, j, k};
              ParametricPoint xi{0.0, 0.0, 0.0};
              double w = 1.0;
              for (int d = 0; d < dim; ++d) {
                xi[d] = lo[d] + h[d] * rule.points[q[d]];
                w *= h[d] * rule.weights[q[d]];
              }
              const Eigen::Matrix<double, 3, Eigen::Dynamic> J = jacobian(patch, xi);
              double dmeasure = 0.0;
              if (dim == 3)
                dmeasure = std::abs(J.col(0).dot(J.col(1).cross(J.col(2))));
              else if (dim == 2)
                dmeasure = J.col(0).cross(J.col(1)).norm();
              else
                dmeasure = J.col(0).norm();
              total += w * dmeasure;
            }
      }
  return total;
}

} // namespace mortise
