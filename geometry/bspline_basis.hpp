#pragma once
// Univariate B-spline and Bernstein bases (The NURBS Book, chapter 2).
// Degrees up to max_degree are supported; the scratch space lives on the stack.

#include "geometry/knot_vector.hpp"

#include <Eigen/Core>

namespace mortise {

constexpr int max_degree = 15;

/// Values of the p + 1 basis functions N_{s-p,p} ... N_{s,p} that are non-zero on span s at u,
/// written to values[0..p]. The NURBS Book A2.2.
void bspline_basis_values(const KnotVector& knots, int span, double u, double* values);

/// Derivatives of order 0..n_derivatives of the p + 1 non-zero basis functions on span s at u.
/// Output: (n_derivatives + 1) x (p + 1); row k holds the k-th derivatives, column j function
/// s-p+j. Derivatives above the degree are zero. The NURBS Book A2.3.
void bspline_basis_derivatives(const KnotVector& knots, int span, double u, int n_derivatives,
                               Eigen::Ref<Eigen::MatrixXd> derivatives);

/// Bernstein polynomials B_{j,p}(t), j = 0..p, on the reference interval t in [0, 1], and their
/// derivatives with respect to t. Output as in bspline_basis_derivatives.
void bernstein_derivatives(int degree, double t, int n_derivatives,
                           Eigen::Ref<Eigen::MatrixXd> derivatives);

} // namespace mortise
