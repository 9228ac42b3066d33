#pragma once
// Quadrature rules on the reference interval [0, 1] and integrals over patches.

#include "geometry/nurbs_patch.hpp"

#include <vector>

namespace mortise {

struct QuadratureRule {
  std::vector<double> points;  ///< in [0, 1], increasing
  std::vector<double> weights; ///< summing to 1
  int size() const { return static_cast<int>(points.size()); }
};

/// n-point Gauss-Legendre rule on [0, 1]: exact for polynomials of degree 2n - 1. Nodes by Newton's
/// method on the Legendre polynomial P_n (three-term recurrence), as in Numerical Recipes' gauleg.
QuadratureRule gauss_legendre(int n);

/// n-point Gauss-Lobatto-Legendre rule on [0, 1] (n >= 2), end points included: exact for degree
/// 2n - 3. Interior nodes are the roots of P'_{n-1}.
QuadratureRule gauss_lobatto(int n);

/// Measure of the patch (length, area or volume) by Gauss quadrature with n_points per direction
/// on every element: the integral of |det J| (volume), |x_u x x_v| (area) or |x_u| (length).
double measure(const NurbsPatch& patch, int n_points);

} // namespace mortise
