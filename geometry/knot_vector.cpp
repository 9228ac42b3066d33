#include "geometry/knot_vector.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace mortise {

KnotVector::KnotVector(int degree, std::vector<double> knots)
    : degree_(degree), knots_(std::move(knots)) {
  MORTISE_CHECK(degree_ >= 0, "degree " << degree_ << " is negative; expected degree >= 0");
  MORTISE_CHECK(degree_ <= max_degree,
                "degree " << degree_ << " is too high; expected degree <= " << max_degree);
  const int p = degree_;
  const int m = size();
  MORTISE_CHECK(m >= 2 * (p + 1), "a knot vector of degree " << p << " needs at least "
                                                             << 2 * (p + 1) << " knots, got " << m);
  for (int i = 0; i < m; ++i) {
    MORTISE_CHECK(std::isfinite(knots_[i]), "knot " << i << " is not a finite number");
    MORTISE_CHECK(i == 0 || knots_[i - 1] <= knots_[i],
                  "knots must not decrease: knot " << i - 1 << " = " << knots_[i - 1] << " > knot "
                                                   << i << " = " << knots_[i]);
  }
  MORTISE_CHECK(knots_.front() < knots_.back(), "the knot vector spans a domain of zero length ["
                                                    << knots_.front() << ", " << knots_.back()
                                                    << "]");
  MORTISE_CHECK(multiplicity(knots_.front()) == p + 1 && multiplicity(knots_.back()) == p + 1,
                "the knot vector is not open: the first and the last knot must each appear exactly "
                    << p + 1 << " times for degree " << p << " (they appear "
                    << multiplicity(knots_.front()) << " and " << multiplicity(knots_.back())
                    << " times)");
  for (const double u : unique_knots()) {
    if (u == knots_.front() || u == knots_.back())
      continue;
    MORTISE_CHECK(multiplicity(u) <= std::max(p, 1),
                  "interior knot " << u << " appears " << multiplicity(u)
                                   << " times; expected at most the degree " << p);
  }
  for (int i = p; i < m - p - 1; ++i)
    if (knots_[i] < knots_[i + 1])
      element_spans_.push_back(i);
}

KnotVector KnotVector::uniform(int degree, int n_elements, double a, double b) {
  MORTISE_CHECK(n_elements >= 1,
                "a uniform knot vector needs at least one element, got " << n_elements);
  std::vector<double> knots(degree + 1, a);
  for (int e = 1; e < n_elements; ++e)
    knots.push_back(a + (b - a) * e / n_elements);
  knots.insert(knots.end(), degree + 1, b);
  return KnotVector(degree, std::move(knots));
}

std::vector<double> KnotVector::unique_knots() const {
  std::vector<double> unique;
  for (const double u : knots_)
    if (unique.empty() || unique.back() != u)
      unique.push_back(u);
  return unique;
}

int KnotVector::multiplicity(double u) const {
  const auto range = std::equal_range(knots_.begin(), knots_.end(), u);
  return static_cast<int>(range.second - range.first);
}

int KnotVector::find_span(double u) const {
  const int n = n_basis(); // A2.1 with n there = n_basis - 1
  const int p = degree_;
  if (u >= knots_[n])
    return element_spans_.back();
  if (u <= knots_[p])
    return element_spans_.front();
  int low = p;
  int high = n;
  int mid = (low + high) / 2;
  while (u < knots_[mid] || u >= knots_[mid + 1]) {
    if (u < knots_[mid])
      high = mid;
    else
      low = mid;
    mid = (low + high) / 2;
  }
  return mid;
}

} // namespace mortise
