#include "contact/slave_surface.hpp"

#include "geometry/error.hpp"
#include "geometry/quadrature.hpp"

#include <algorithm>
#include <map>

namespace mortise {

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
  const QuadratureRule rule = gauss_legendre(n_gauss);
  for (const FaceGeometry& f : mesh.faces.at(face)) {
    SlaveFacet facet;
    for (const int node : f.nodes)
      facet.points.push_back(point_of.at(node));
    const int n_local = static_cast<int>(f.nodes.size());
    facet.values.resize(n_gauss * n_gauss, n_local);
    facet.weights.resize(n_gauss * n_gauss);
    facet.points_x.resize(n_gauss * n_gauss, 3);
    Eigen::MatrixXd X(n_local, 3);
    for (int a = 0; a < n_local; ++a)
      X.row(a) = mesh.reference_nodes.row(f.nodes[a]);
    Eigen::VectorXd R;
    Eigen::MatrixXd dR;
    for (int j = 0; j < n_gauss; ++j)
      for (int i = 0; i < n_gauss; ++i) {
        const int g = i + n_gauss * j;
        evaluate_local_basis(f.basis, {rule.points[i], rule.points[j], 0.0}, R, dR);
        const Eigen::Matrix<double, 3, 2> T = X.transpose() * dR;
        facet.values.row(g) = R.transpose();
        facet.weights[g] = rule.weights[i] * rule.weights[j] * T.col(0).cross(T.col(1)).norm();
        facet.points_x.row(g) = (X.transpose() * R).transpose();
        for (int a = 0; a < n_local; ++a) // A_A (40)
          slave.areas[facet.points[a]] += R[a] * facet.weights[g];
      }
    const Eigen::Vector3d diagonal = X.colwise().maxCoeff() - X.colwise().minCoeff();
    slave.largest_facet = std::max(slave.largest_facet, diagonal.norm());
    slave.facets.push_back(std::move(facet));
  }
  return slave;
}

} // namespace mortise
