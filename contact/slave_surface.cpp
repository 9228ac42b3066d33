#include "contact/slave_surface.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <map>

namespace mortise {
namespace {

/// The collapsed edges of a NURBS facet (the local functions of a row all on one node) with
/// the next row, whose nodes must differ from the pole's.
std::vector<PoleRow> pole_rows(const LocalBasis& basis, const std::vector<int>& points) {
  std::vector<PoleRow> rows;
  if (!basis.is_nurbs() || basis.dimension != 2)
    return rows;
  const int n0 = basis.degree[0] + 1, n1 = basis.degree[1] + 1;
  auto local = [n0](int i, int j) { return i + n0 * j; };
  auto add = [&](int along, int edge, int next) {
    PoleRow row;
    row.along = along;
    const int n = along == 0 ? n0 : n1;
    for (int k = 0; k < n; ++k) {
      row.pole.push_back(along == 0 ? local(k, edge) : local(edge, k));
      row.ring.push_back(along == 0 ? local(k, next) : local(next, k));
    }
    const int node = points[row.pole.front()];
    for (const int a : row.pole)
      if (points[a] != node)
        return;
    for (const int b : row.ring)
      if (points[b] == node)
        return;
    rows.push_back(std::move(row));
  };
  if (n0 >= 2 && n1 >= 2) {
    add(1, 0, 1);
    add(1, n0 - 1, n0 - 2);
    add(0, 0, 1);
    add(0, n1 - 1, n1 - 2);
  }
  return rows;
}

} // namespace

Eigen::VectorXd multiplier_functions(const SlaveFacet& facet, const ParametricPoint& t) {
  Eigen::VectorXd R, R_mid;
  Eigen::MatrixXd dR;
  evaluate_local_basis(facet.basis, t, R, dR);
  Eigen::VectorXd phi = R;
  for (const PoleRow& row : facet.poles) {
    // rho_B = R_B / sum_ring R depends on the coordinate along the row only: taken across the
    // middle of the facet, where the ring's sum is positive
    ParametricPoint middle = t;
    middle[1 - row.along] = 0.5;
    evaluate_local_basis(facet.basis, middle, R_mid, dR);
    double ring_sum = 0.0, pole_sum = 0.0;
    for (const int b : row.ring)
      ring_sum += R_mid[b];
    for (const int a : row.pole) {
      pole_sum += R[a];
      phi[a] = 0.0;
    }
    for (const int b : row.ring)
      phi[b] += pole_sum * R_mid[b] / ring_sum;
  }
  return phi;
}

SlaveSurface slave_surface(const BodyDiscretization& mesh, int body, const std::string& face,
                           int n_gauss) {
  MORTISE_CHECK(n_gauss >= 1,
                "the Gauss points per slave facet must be at least 1, got " << n_gauss);
  SlaveSurface slave;
  slave.body = body;
  slave.face = face;
  slave.n_gauss = n_gauss;
  slave.nodes = mesh.boundary_nodes(face); // throws naming the face
  std::map<int, int> point_of;
  for (int a = 0; a < slave.n_points(); ++a)
    point_of[slave.nodes[a]] = a;
  slave.areas.setZero(slave.n_points());
  const TensorRule rule = tensor_gauss_rule(2, {n_gauss, n_gauss, 1});
  for (const FaceGeometry& f : mesh.faces.at(face)) {
    SlaveFacet facet;
    for (const int node : f.nodes)
      facet.points.push_back(point_of.at(node));
    facet.basis = f.basis;
    facet.poles = pole_rows(f.basis, facet.points);
    for (const PoleRow& row : facet.poles) {
      std::vector<int>& ring = slave.pole_rings[facet.points[row.pole.front()]];
      for (const int b : row.ring)
        ring.push_back(facet.points[b]);
    }
    const int n_local = static_cast<int>(f.nodes.size());
    Eigen::MatrixXd X(n_local, 3);
    for (int a = 0; a < n_local; ++a)
      X.row(a) = mesh.reference_nodes.row(f.nodes[a]);
    BasisValues v = basis_values(f.basis, rule, update_values | update_measure | update_points, X);
    facet.multipliers = v.values;
    if (!facet.poles.empty())
      for (int g = 0; g < rule.n_points(); ++g)
        facet.multipliers.row(g) = multiplier_functions(facet, rule.point(g)).transpose();
    facet.values = std::move(v.values);
    facet.weights = std::move(v.measure);
    facet.points_x = std::move(v.points);
    for (int g = 0; g < rule.n_points(); ++g)
      for (int a = 0; a < n_local; ++a) // A_A (40)
        slave.areas[facet.points[a]] += facet.multipliers(g, a) * facet.weights[g];
    const Eigen::Vector3d diagonal = X.colwise().maxCoeff() - X.colwise().minCoeff();
    slave.largest_facet = std::max(slave.largest_facet, diagonal.norm());
    slave.facets.push_back(std::move(facet));
  }
  for (auto& [pole, ring] : slave.pole_rings) {
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  }
  return slave;
}

} // namespace mortise
