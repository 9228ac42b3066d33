#include "geometry/bspline_basis.hpp"

#include "core/error.hpp"

#include <algorithm>

namespace mortise {

void bspline_basis_values(const KnotVector& knots, int span, double u, double* values) {
  const int p = knots.degree();
  MORTISE_CHECK(p <= max_degree, "degree " << p << " exceeds the supported maximum " << max_degree);
  const std::span<const double> U = knots.knots();
  double left[max_degree + 1];
  double right[max_degree + 1];
  values[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - U[span + 1 - j];
    right[j] = U[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = values[r] / (right[r + 1] + left[j - r]);
      values[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    values[j] = saved;
  }
}

void bspline_basis_derivatives(const KnotVector& knots, int span, double u, int n_derivatives,
                               Eigen::Ref<Eigen::MatrixXd> derivatives) {
  const int p = knots.degree();
  MORTISE_CHECK(p <= max_degree, "degree " << p << " exceeds the supported maximum " << max_degree);
  MORTISE_ASSERT(derivatives.rows() == n_derivatives + 1 && derivatives.cols() == p + 1);
  const std::span<const double> U = knots.knots();
  // A2.3: ndu holds the basis functions (upper triangle) and knot differences (lower triangle).
  double ndu[max_degree + 1][max_degree + 1];
  double a[2][max_degree + 1];
  double left[max_degree + 1];
  double right[max_degree + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - U[span + 1 - j];
    right[j] = U[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j)
    derivatives(0, j) = ndu[j][p];
  const int n = std::min(n_derivatives, p);
  for (int r = 0; r <= p; ++r) {
    int s1 = 0;
    int s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= n; ++k) {
      double d = 0.0;
      const int rk = r - k;
      const int pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      derivatives(k, r) = d;
      std::swap(s1, s2);
    }
  }
  // Multiply by p! / (p - k)!.
  int factor = p;
  for (int k = 1; k <= n; ++k) {
    for (int j = 0; j <= p; ++j)
      derivatives(k, j) *= factor;
    factor *= (p - k);
  }
  for (int k = n + 1; k <= n_derivatives; ++k)
    derivatives.row(k).setZero();
}

void bernstein_derivatives(int degree, double t, int n_derivatives,
                           Eigen::Ref<Eigen::MatrixXd> derivatives) {
  // Bernstein polynomials are the B-splines of the knot vector {0^(p+1), 1^(p+1)}.
  static thread_local KnotVector bezier_knots[max_degree + 1];
  MORTISE_CHECK(degree >= 0 && degree <= max_degree,
                "degree " << degree << " outside the supported range 0.." << max_degree);
  KnotVector& knots = bezier_knots[degree];
  if (knots.size() == 0) {
    std::vector<double> U(degree + 1, 0.0);
    U.insert(U.end(), degree + 1, 1.0);
    knots = KnotVector(degree, std::move(U));
  }
  bspline_basis_derivatives(knots, degree, t, n_derivatives, derivatives);
}

} // namespace mortise
