#pragma once
// Bezier extraction (Borden, Scott, Evans, Hughes 2011): on every element e the B-spline functions
// are N_e = C_e B, with B the Bernstein polynomials of the element mapped to [0, 1]. C_e is
// computed here by knot insertion (A5.4) up to multiplicity p at every interior knot, which is how
// Borden et al. derive it.

#include "geometry/nurbs_patch.hpp"

#include <vector>

namespace mortise {

/// Extraction operators of one knot vector.
struct BezierExtraction1D {
  int degree = 0;
  /// Per element: (p+1 x p+1); row i is local B-spline function first_function[e] + i, column j the
  /// Bernstein polynomial B_{j,p} on the element.
  std::vector<Eigen::MatrixXd> operators;
  std::vector<int> first_function; ///< global index of the first non-zero function, per element
  std::vector<double> breakpoints; ///< element e spans [breakpoints[e], breakpoints[e+1]]
  int n_elements() const { return static_cast<int>(operators.size()); }
};

BezierExtraction1D bezier_extraction(const KnotVector& kv);

/// Extraction of a whole patch: one 1D extraction per direction; elements are numbered with the
/// first direction fastest, e = e_0 + n_e0 (e_1 + n_e1 e_2).
struct BezierExtraction {
  std::vector<BezierExtraction1D> directions;

  int n_elements() const;
  /// Tensor index (e_0, e_1, e_2) of element e (unused directions give 0).
  std::array<int, 3> element_index(int element) const;
  /// C_e of the element: (n_local x n_local) = C_2 (x) C_1 (x) C_0, local functions and Bernstein
  /// polynomials both with the first direction fastest.
  Eigen::MatrixXd element_operator(int element) const;
  /// Global control point indices of the element's n_local functions, first direction fastest.
  std::vector<int> element_control_points(const NurbsPatch& patch, int element) const;
};

BezierExtraction bezier_extraction(const NurbsPatch& patch);

/// The element's rational Bezier control points in homogeneous form, (n_local x 4): Qw = C_e^T
/// Pw_e, ordered as the Bernstein polynomials (first direction fastest). `homogeneous` is
/// patch.homogeneous(), passed in so that a loop over elements computes it once.
HomogeneousNet element_bezier_points(const NurbsPatch& patch, const HomogeneousNet& homogeneous,
                                     const BezierExtraction& extraction, int element);

} // namespace mortise
