#include "geometry/c1_pieces.hpp"

#include "core/error.hpp"

#include <array>
#include <span>

namespace mortise {

std::vector<std::pair<NurbsPatch, std::vector<int>>> c1_pieces(const NurbsPatch& surface) {
  std::array<std::vector<std::pair<double, double>>, 2> ranges;
  for (int d = 0; d < 2; ++d) {
    const KnotVector& kv = surface.knot_vector(d);
    const std::vector<double> unique = kv.unique_knots();
    double start = unique.front();
    for (std::size_t k = 1; k < unique.size(); ++k)
      if (k + 1 == unique.size() || kv.multiplicity(unique[k]) >= kv.degree()) {
        ranges[d].emplace_back(start, unique[k]);
        start = unique[k];
      }
  }
  auto clipped = [&](int d, double a, double b, std::vector<int>& indices) {
    const KnotVector& kv = surface.knot_vector(d);
    const int p = kv.degree();
    const std::span<const double> U = kv.knots();
    std::vector<double> knots(p + 1, a);
    for (const double u : U)
      if (u > a && u < b)
        knots.push_back(u);
    knots.insert(knots.end(), p + 1, b);
    for (int i = 0; i < kv.n_basis(); ++i)
      if (U[i] < b && U[i + p + 1] > a)
        indices.push_back(i);
    MORTISE_ASSERT(static_cast<int>(indices.size()) == static_cast<int>(knots.size()) - p - 1);
    return KnotVector(p, knots);
  };
  std::vector<std::pair<NurbsPatch, std::vector<int>>> pieces;
  for (const auto& [v0, v1] : ranges[1])
    for (const auto& [u0, u1] : ranges[0]) {
      std::vector<int> iu, iv;
      std::vector<KnotVector> kvs{clipped(0, u0, u1, iu), clipped(1, v0, v1, iv)};
      std::vector<int> indices;
      for (const int j : iv)
        for (const int i : iu)
          indices.push_back(surface.index(i, j));
      ControlNet points(indices.size(), 3);
      Eigen::VectorXd weights(indices.size());
      for (std::size_t a = 0; a < indices.size(); ++a) {
        points.row(a) = surface.control_points().row(indices[a]);
        weights[a] = surface.weights()[indices[a]];
      }
      pieces.emplace_back(NurbsPatch(std::move(kvs), points, weights), std::move(indices));
    }
  return pieces;
}

} // namespace mortise
