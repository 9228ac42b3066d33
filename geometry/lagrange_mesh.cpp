#include "geometry/lagrange_mesh.hpp"

#include "core/error.hpp"
#include "geometry/quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace mortise {

std::vector<double> lagrange_nodes(int order, NodePlacement placement) {
  MORTISE_CHECK(order >= 1 && order <= 4,
                "Lagrange elements of order 1 to 4 are supported, got " << order);
  if (placement == NodePlacement::gauss_lobatto)
    return gauss_lobatto(order + 1).points;
  std::vector<double> nodes(order + 1);
  for (int i = 0; i <= order; ++i)
    nodes[i] = static_cast<double>(i) / order;
  return nodes;
}

void lagrange_basis(const std::vector<double>& nodes, double t, int n_derivatives,
                    Eigen::Ref<Eigen::MatrixXd> values) {
  const int n = static_cast<int>(nodes.size());
  MORTISE_ASSERT(values.rows() == n_derivatives + 1 && values.cols() == n && n_derivatives <= 2);
  // L_i = prod_{j != i} (t - t_j) / (t_i - t_j); derivatives by the product rule.
  for (int i = 0; i < n; ++i) {
    double denominator = 1.0;
    for (int j = 0; j < n; ++j)
      if (j != i)
        denominator *= nodes[i] - nodes[j];
    double value = 1.0, first = 0.0, second = 0.0;
    for (int j = 0; j < n; ++j) {
      if (j == i)
        continue;
      const double factor = t - nodes[j];
      second = second * factor + 2.0 * first;
      first = first * factor + value;
      value *= factor;
    }
    values(0, i) = value / denominator;
    if (n_derivatives >= 1)
      values(1, i) = first / denominator;
    if (n_derivatives >= 2)
      values(2, i) = second / denominator;
  }
}

namespace {

/// Element boundaries of one direction: the NURBS breakpoints, or the matched rule's.
std::vector<double> element_breaks(const KnotVector& kv, bool matched, int order) {
  const std::vector<double> breaks = kv.unique_knots();
  if (!matched)
    return breaks;
  const int n_e = static_cast<int>(breaks.size()) - 1;
  const int m = std::max(1, (kv.n_basis() - 1) / order);
  std::vector<double> result(m + 1);
  for (int k = 0; k <= m; ++k) {
    const double s = static_cast<double>(k) * n_e / m; // position in element-index space
    const int j = std::min(static_cast<int>(std::floor(s)), n_e - 1);
    result[k] = breaks[j] + (s - j) * (breaks[j + 1] - breaks[j]);
  }
  result.front() = breaks.front();
  result.back() = breaks.back();
  return result;
}

int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a)
    a = parent[a] = parent[parent[a]];
  return a;
}

struct PatchGrid {
  std::array<std::vector<double>, 3> breaks;
  std::array<int, 3> size{1, 1, 1}; ///< nodes per direction: m p + 1
  int offset = 0;                   ///< first grid node of this patch in the global numbering
  int index(int i, int j, int k) const { return offset + i + size[0] * (j + size[1] * k); }
};

} // namespace

LagrangeMesh to_lagrange(const MultiPatch& multipatch, const LagrangeConversion& conversion) {
  const int p = conversion.order;
  const std::vector<double> t = lagrange_nodes(p, conversion.placement);
  MORTISE_CHECK(multipatch.parametric_dimension() == 3,
                "Lagrange conversion needs volume patches; the model has "
                    << multipatch.parametric_dimension() << " parametric directions");
  const int n_patches = static_cast<int>(multipatch.patches.size());

  // Directions that keep the NURBS elements under a matched surface: its normal direction.
  std::vector<std::array<bool, 3>> matched(
      n_patches, {conversion.matched, conversion.matched, conversion.matched});
  if (conversion.matched && !conversion.matched_surface.empty()) {
    const auto surface = multipatch.boundaries.find(conversion.matched_surface);
    MORTISE_CHECK(surface != multipatch.boundaries.end(),
                  "no boundary named \"" << conversion.matched_surface << "\" to match on");
    for (const PatchSide& s : surface->second)
      matched[s.patch][side_direction(s.side)] = false;
  }

  std::vector<PatchGrid> grids(n_patches);
  int n_grid = 0;
  for (int q = 0; q < n_patches; ++q) {
    for (int d = 0; d < 3; ++d) {
      grids[q].breaks[d] = element_breaks(multipatch.patches[q].knot_vector(d), matched[q][d], p);
      grids[q].size[d] = (static_cast<int>(grids[q].breaks[d].size()) - 1) * p + 1;
    }
    grids[q].offset = n_grid;
    n_grid += grids[q].size[0] * grids[q].size[1] * grids[q].size[2];
  }

  // Nodes on conforming interfaces are one node: union of the two sides' grid nodes.
  std::vector<int> parent(n_grid);
  std::iota(parent.begin(), parent.end(), 0);
  for (const Interface& f : multipatch.interfaces) {
    const PatchGrid& a = grids[f.first.patch];
    const PatchGrid& b = grids[f.second.patch];
    const int na = side_direction(f.first.side);
    const int nb = side_direction(f.second.side);
    std::array<int, 3> count{1, 1, 1};
    for (int d = 0; d < 3; ++d) {
      if (d == na)
        continue;
      MORTISE_CHECK(a.size[d] == b.size[f.direction_map[d]],
                    "the Lagrange elements of patch " << f.first.patch << " and patch "
                                                      << f.second.patch
                                                      << " do not meet at their interface; "
                                                         "match the directions alike");
      count[d] = a.size[d];
    }
    for (int k = 0; k < count[2]; ++k)
      for (int j = 0; j < count[1]; ++j)
        for (int i = 0; i < count[0]; ++i) {
          std::array<int, 3> ia{i, j, k};
          ia[na] = side_is_max(f.first.side) ? a.size[na] - 1 : 0;
          std::array<int, 3> ib{0, 0, 0};
          ib[nb] = side_is_max(f.second.side) ? b.size[nb] - 1 : 0;
          for (int d = 0; d < 3; ++d)
            if (d != na)
              ib[f.direction_map[d]] =
                  f.orientation[d] ? ia[d] : b.size[f.direction_map[d]] - 1 - ia[d];
          const int ra = find_root(parent, a.index(ia[0], ia[1], ia[2]));
          const int rb = find_root(parent, b.index(ib[0], ib[1], ib[2]));
          parent[std::max(ra, rb)] = std::min(ra, rb);
        }
  }

  // Compact numbering; a node's position comes from the first patch that owns it.
  LagrangeMesh mesh;
  mesh.order = p;
  mesh.placement = conversion.placement;
  std::vector<int> node_of(n_grid, -1);
  std::vector<Eigen::Vector3d> positions;
  auto parameter = [&](const PatchGrid& g, int d, int index) {
    const int n_e = static_cast<int>(g.breaks[d].size()) - 1;
    const int e = std::min(index / p, n_e - 1);
    const int i = index - e * p;
    return g.breaks[d][e] + t[i] * (g.breaks[d][e + 1] - g.breaks[d][e]);
  };
  std::vector<char> on_side;
  for (int q = 0; q < n_patches; ++q) {
    const PatchGrid& g = grids[q];
    for (int k = 0; k < g.size[2]; ++k)
      for (int j = 0; j < g.size[1]; ++j)
        for (int i = 0; i < g.size[0]; ++i) {
          const int root = find_root(parent, g.index(i, j, k));
          if (node_of[root] < 0) {
            node_of[root] = static_cast<int>(positions.size());
            positions.push_back(
                evaluate(multipatch.patches[q],
                         {parameter(g, 0, i), parameter(g, 1, j), parameter(g, 2, k)}));
            on_side.push_back(i == 0 || j == 0 || k == 0 || i == g.size[0] - 1 ||
                              j == g.size[1] - 1 || k == g.size[2] - 1);
          }
        }
  }
  // Welding, as global_control_points does for control points: nodes on a side of their patch
  // that coincide (to 1e-10 of the model's size: a collapsed pole or edge, a seam, patches that
  // meet) are one node.
  {
    const double tolerance = std::max(1e-300, 1e-10 * model_size(multipatch));
    std::map<std::array<long long, 3>, int> first_at;
    std::vector<int> number(positions.size(), -1);
    std::vector<Eigen::Vector3d> kept;
    for (std::size_t a = 0; a < positions.size(); ++a) {
      if (on_side[a]) {
        std::array<long long, 3> cell;
        for (int i = 0; i < 3; ++i)
          cell[i] = std::llround(positions[a][i] / tolerance);
        const auto [it, inserted] = first_at.emplace(cell, static_cast<int>(kept.size()));
        if (!inserted) {
          number[a] = it->second;
          continue;
        }
      }
      number[a] = static_cast<int>(kept.size());
      kept.push_back(positions[a]);
    }
    for (int& n : node_of)
      if (n >= 0)
        n = number[n];
    positions = std::move(kept);
  }
  mesh.nodes.resize(static_cast<int>(positions.size()), 3);
  for (int a = 0; a < static_cast<int>(positions.size()); ++a)
    mesh.nodes.row(a) = positions[a].transpose();
  auto node = [&](const PatchGrid& g, int i, int j, int k) {
    return node_of[find_root(parent, g.index(i, j, k))];
  };

  // Hexahedra, and for each patch the element index of element box (e0, e1, e2).
  std::vector<std::array<int, 3>> n_elements(n_patches);
  std::vector<int> first_element(n_patches);
  for (int q = 0; q < n_patches; ++q) {
    const PatchGrid& g = grids[q];
    for (int d = 0; d < 3; ++d)
      n_elements[q][d] = (g.size[d] - 1) / p;
    first_element[q] = mesh.n_elements();
    for (int e2 = 0; e2 < n_elements[q][2]; ++e2)
      for (int e1 = 0; e1 < n_elements[q][1]; ++e1)
        for (int e0 = 0; e0 < n_elements[q][0]; ++e0) {
          for (int k = 0; k <= p; ++k)
            for (int j = 0; j <= p; ++j)
              for (int i = 0; i <= p; ++i)
                mesh.connectivity.push_back(node(g, e0 * p + i, e1 * p + j, e2 * p + k));
          mesh.element_patch.push_back(q);
        }
  }
  mesh.region_names = multipatch.patch_names;

  // Boundary quadrilaterals, oriented as boundary(patch, side): outward normals.
  for (const auto& [name, sides] : multipatch.boundaries) {
    BoundaryQuads& quads = mesh.boundaries[name];
    for (const PatchSide& s : sides) {
      const PatchGrid& g = grids[s.patch];
      const int d = side_direction(s.side);
      const bool is_max = side_is_max(s.side);
      const int f0 = is_max ? (d + 1) % 3 : (d + 2) % 3;
      const int f1 = is_max ? (d + 2) % 3 : (d + 1) % 3;
      const std::array<int, 3>& ne = n_elements[s.patch];
      for (int b1 = 0; b1 < ne[f1]; ++b1)
        for (int b0 = 0; b0 < ne[f0]; ++b0) {
          std::array<int, 3> e{0, 0, 0};
          e[d] = is_max ? ne[d] - 1 : 0;
          e[f0] = b0;
          e[f1] = b1;
          for (int j = 0; j <= p; ++j)
            for (int i = 0; i <= p; ++i) {
              std::array<int, 3> gi{0, 0, 0};
              gi[d] = is_max ? g.size[d] - 1 : 0;
              gi[f0] = e[f0] * p + i;
              gi[f1] = e[f1] * p + j;
              quads.connectivity.push_back(node(g, gi[0], gi[1], gi[2]));
            }
          quads.element.push_back(first_element[s.patch] + e[0] + ne[0] * (e[1] + ne[1] * e[2]));
          quads.side.push_back(s.side);
        }
    }
  }
  return mesh;
}

Eigen::Vector3d lagrange_point(const LagrangeMesh& mesh, int element, const ParametricPoint& t) {
  const int n = mesh.order + 1;
  const std::vector<double> nodes = lagrange_nodes(mesh.order, mesh.placement);
  std::array<Eigen::MatrixXd, 3> L;
  for (int d = 0; d < 3; ++d) {
    L[d].resize(1, n);
    lagrange_basis(nodes, t[d], 0, L[d]);
  }
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  const int* local = mesh.element_nodes(element);
  int a = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i, ++a)
        x += L[0](0, i) * L[1](0, j) * L[2](0, k) * mesh.nodes.row(local[a]).transpose();
  return x;
}

LagrangeMeshStatistics mesh_statistics(const LagrangeMesh& mesh) {
  LagrangeMeshStatistics stats;
  if (mesh.n_nodes() > 0) {
    stats.low = mesh.nodes.colwise().minCoeff().transpose();
    stats.high = mesh.nodes.colwise().maxCoeff().transpose();
  }
  const int n = mesh.order + 1;
  const std::vector<double> nodes = lagrange_nodes(mesh.order, mesh.placement);
  const QuadratureRule rule = gauss_legendre(n);
  // The 1D values and first derivatives at the quadrature points, once.
  std::vector<Eigen::MatrixXd> basis(rule.size(), Eigen::MatrixXd(2, n));
  for (int q = 0; q < rule.size(); ++q)
    lagrange_basis(nodes, rule.points[q], 1, basis[q]);
  stats.min_det_j = std::numeric_limits<double>::infinity();
  stats.max_det_j = -stats.min_det_j;
  for (int e = 0; e < mesh.n_elements(); ++e) {
    const int* local = mesh.element_nodes(e);
    bool inverted = false;
    for (int qk = 0; qk < rule.size(); ++qk)
      for (int qj = 0; qj < rule.size(); ++qj)
        for (int qi = 0; qi < rule.size(); ++qi) {
          Eigen::Matrix3d J = Eigen::Matrix3d::Zero(); // dx/dt, column d the derivative in t_d
          int a = 0;
          for (int k = 0; k < n; ++k)
            for (int j = 0; j < n; ++j)
              for (int i = 0; i < n; ++i, ++a) {
                const Eigen::Vector3d x = mesh.nodes.row(local[a]).transpose();
                J.col(0) += basis[qi](1, i) * basis[qj](0, j) * basis[qk](0, k) * x;
                J.col(1) += basis[qi](0, i) * basis[qj](1, j) * basis[qk](0, k) * x;
                J.col(2) += basis[qi](0, i) * basis[qj](0, j) * basis[qk](1, k) * x;
              }
          const double det = J.determinant();
          stats.volume += det * rule.weights[qi] * rule.weights[qj] * rule.weights[qk];
          stats.min_det_j = std::min(stats.min_det_j, det);
          stats.max_det_j = std::max(stats.max_det_j, det);
          inverted = inverted || det <= 0;
        }
    stats.inverted_elements += inverted;
  }
  if (mesh.n_elements() == 0)
    stats.min_det_j = stats.max_det_j = 0.0;
  return stats;
}

} // namespace mortise
