#pragma once
// KnotVector: an open, non-uniform knot vector with multiplicities.
//
// Terminology (used throughout mortise)
// - degree p: the polynomial degree of the B-spline basis. mortise always says "degree"; the
// paper's
//   "order p" (N2, L2) means degree p as well. Order, where it is used at all, is p + 1.
// - knots: the non-decreasing sequence xi_0 <= xi_1 <= ... <= xi_{m}, m + 1 = n + p + 1 entries,
//   where n is the number of basis functions (control points in this direction).
// - open: the first and the last knot are repeated p + 1 times, so the curve interpolates its end
//   control points. mortise accepts open knot vectors only.
// - unique knots (breakpoints): the distinct values; the multiplicity of a unique knot is how often
//   it repeats. An interior knot of multiplicity k leaves the basis C^{p-k} there; k <= p
//   (k = 1 for degree 0).
// - span i: the half-open interval [xi_i, xi_{i+1}); it is non-zero when xi_i < xi_{i+1}. The last
//   non-zero span is closed on the right so that the end of the domain belongs to it.
// - element: a non-zero span (a non-zero knot span box for patches of several directions).
// - domain: [xi_p, xi_n], which for an open knot vector is [xi_0, xi_m].
// Indices are 0-based, as in the C code of The NURBS Book (Piegl & Tiller, 2nd ed.).

#include <span>
#include <vector>

namespace mortise {

class KnotVector {
public:
  KnotVector() = default;

  /// Validates and stores: degree >= 0, at least 2 (p + 1) knots, non-decreasing, finite, open
  /// (end knots repeated p + 1 times, no more), interior multiplicities <= max(p, 1), a domain of
  /// non-zero length. Throws mortise::Error naming what is wrong.
  KnotVector(int degree, std::vector<double> knots);

  /// The open knot vector on [a, b] with interior knots uniformly spaced: n_elements spans.
  static KnotVector uniform(int degree, int n_elements, double a = 0.0, double b = 1.0);

  /// The highest degree accepted (beyond it the basis is neither useful nor cheap).
  static constexpr int max_degree = 64;
  int degree() const { return degree_; }
  std::span<const double> knots() const { return knots_; }
  double operator[](int i) const { return knots_[i]; }
  int size() const { return static_cast<int>(knots_.size()); }

  int n_basis() const { return size() - degree_ - 1; }
  double first() const { return knots_.front(); }
  double last() const { return knots_.back(); }

  /// Distinct knot values, increasing (breakpoints), including both ends.
  std::vector<double> unique_knots() const;
  /// Multiplicity of the value u in the knot vector (0 if absent), exact comparison.
  int multiplicity(double u) const;
  /// Number of non-zero spans.
  int n_elements() const { return static_cast<int>(element_spans_.size()); }
  /// Span index i (xi_i < xi_{i+1}) of every element, increasing.
  std::span<const int> element_spans() const { return element_spans_; }

  /// The span index s with xi_s <= u < xi_{s+1}, p <= s <= n - 1; u = last() gives the last
  /// non-zero span. u outside the domain is clamped. The NURBS Book A2.1 (binary search).
  int find_span(double u) const;

  /// Continuity C^k at interior unique knot u: p - multiplicity(u).
  int continuity_at(double u) const { return degree_ - multiplicity(u); }

  bool operator==(const KnotVector& other) const = default;

private:
  int degree_ = 0;
  std::vector<double> knots_;
  std::vector<int> element_spans_;
};

} // namespace mortise
