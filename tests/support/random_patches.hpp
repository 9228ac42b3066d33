#pragma once
// Random NURBS patches for property tests: random degrees, non-uniform knots with repeated interior
// knots, random control points and rational weights in [0.5, 2].

#include "geometry/nurbs_patch.hpp"

#include <random>

namespace mortise::test {

inline KnotVector random_knot_vector(std::mt19937& rng, int degree, int n_interior) {
  std::uniform_real_distribution<double> unit(0.05, 0.95);
  std::vector<double> knots(degree + 1, 0.0);
  std::vector<double> interior;
  for (int i = 0; i < n_interior; ++i) {
    const double u = unit(rng);
    interior.push_back(u);
    if (degree >= 2 && i % 3 == 2) // a repeated knot now and then
      interior.push_back(u);
  }
  std::sort(interior.begin(), interior.end());
  knots.insert(knots.end(), interior.begin(), interior.end());
  knots.insert(knots.end(), degree + 1, 1.0);
  return KnotVector(degree, knots);
}

inline NurbsPatch random_patch(std::mt19937& rng, int dimension, bool rational = true) {
  std::uniform_int_distribution<int> degree(1, 3);
  std::uniform_int_distribution<int> interior(0, 3);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  std::vector<KnotVector> kvs;
  int n = 1;
  for (int d = 0; d < dimension; ++d) {
    kvs.push_back(random_knot_vector(rng, degree(rng), interior(rng)));
    n *= kvs.back().n_basis();
  }
  ControlNet points(n, 3);
  Eigen::VectorXd weights(n);
  for (int a = 0; a < n; ++a) {
    for (int c = 0; c < 3; ++c)
      points(a, c) = coordinate(rng);
    weights[a] = rational ? weight(rng) : 1.0;
  }
  return NurbsPatch(kvs, points, weights);
}

inline ParametricPoint random_point(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  return {unit(rng), unit(rng), unit(rng)};
}

} // namespace mortise::test
