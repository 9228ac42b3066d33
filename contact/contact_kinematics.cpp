#include "contact/contact_kinematics.hpp"

namespace mortise {

ContactKinematics contact_kinematics(const Eigen::VectorXd& slave_values,
                                     const std::vector<int>& slave_dofs, const MasterPoint& m,
                                     int master_body, const DofMap& dofs) {
  const int n_s = static_cast<int>(slave_values.size());
  const int n_m = static_cast<int>(m.nodes.size());
  ContactKinematics v;
  const int size = 3 * (n_s + n_m);
  v.dofs = slave_dofs;
  v.dofs.reserve(size);
  for (const int node : m.nodes)
    for (int i = 0; i < 3; ++i)
      v.dofs.push_back(dofs.dof(master_body, node, i));
  const SurfaceFrame& frame = m.projection.frame;
  v.N.setZero(size);
  v.T1.setZero(size);
  v.T2.setZero(size);
  v.N1.setZero(size);
  v.N2.setZero(size);
  for (int a = 0; a < n_s; ++a) {
    v.N.segment<3>(3 * a) = slave_values[a] * frame.normal;
    v.T1.segment<3>(3 * a) = slave_values[a] * frame.tangents.col(0);
    v.T2.segment<3>(3 * a) = slave_values[a] * frame.tangents.col(1);
  }
  for (int b = 0; b < n_m; ++b) {
    const int k = 3 * (n_s + b);
    v.N.segment<3>(k) = -m.values[b] * frame.normal;
    v.T1.segment<3>(k) = -m.values[b] * frame.tangents.col(0);
    v.T2.segment<3>(k) = -m.values[b] * frame.tangents.col(1);
    v.N1.segment<3>(k) = -m.derivatives(b, 0) * frame.normal;
    v.N2.segment<3>(k) = -m.derivatives(b, 1) * frame.normal;
  }
  return v;
}

/// The geometric tangent of one Gauss point without the factor lambda_int w j: the
/// linearization of delta g_N, the paper's (70)-(71) with D_alpha, Nb_alpha of (33)-(35) and
/// A_ab = m_ab - g_N k_ab (11):
///   K = Nb_a D_a^T + D_a Nb_a^T + k_ab D_a D_b^T + g_N m^ab Nb_a Nb_b^T.
/// The signs are those of N_alpha = [0, -R^m_b,alpha n] of formulation.md (32); the restated
/// (70) carries the opposite sign on the Nb terms, which central differences of the residual
/// reject (tests/contact/test_mortar_contact.cpp). Derivation: with delta xi = D . delta u (the
/// variation of (3)) and Delta n = -m^ab (n . Delta tau_a) tau_b,
///   Delta delta g_N = -(delta x_m,a . n) Delta xi^a + (delta x_s - delta x_m) . Delta n.
Eigen::MatrixXd gap_second_variation(const ContactKinematics& v, const SurfaceFrame& frame,
                                     double g) {
  const Eigen::Matrix2d& k = frame.curvature;
  const Eigen::Matrix2d& mi = frame.inverse_metric;
  const Eigen::Matrix2d A = frame.metric - g * k;
  const double det = A.determinant();
  const Eigen::VectorXd P1 = v.T1 - g * v.N1, P2 = v.T2 - g * v.N2;
  const Eigen::VectorXd D1 = (A(1, 1) * P1 - A(0, 1) * P2) / det;
  const Eigen::VectorXd D2 = (A(0, 0) * P2 - A(0, 1) * P1) / det;
  const Eigen::VectorXd Nb1 = v.N1 - k(0, 0) * D1 - k(0, 1) * D2;
  const Eigen::VectorXd Nb2 = v.N2 - k(0, 1) * D1 - k(1, 1) * D2;
  Eigen::MatrixXd K = g * (mi(0, 0) * Nb1 * Nb1.transpose() +
                           mi(0, 1) * (Nb1 * Nb2.transpose() + Nb2 * Nb1.transpose()) +
                           mi(1, 1) * Nb2 * Nb2.transpose());
  K += D1 * Nb1.transpose() + D2 * Nb2.transpose() + Nb1 * D1.transpose() + Nb2 * D2.transpose();
  K += k(0, 0) * D1 * D1.transpose() + k(1, 1) * D2 * D2.transpose() +
       k(0, 1) * (D1 * D2.transpose() + D2 * D1.transpose());
  return K;
}

Eigen::MatrixXd kink_second_variation(const Eigen::VectorXd& slave_values, const MasterPoint& m,
                                      double smallest_gap) {
  const int n_s = static_cast<int>(slave_values.size());
  const int n_m = static_cast<int>(m.nodes.size());
  const int size = 3 * (n_s + n_m);
  const Eigen::Vector3d n = m.projection.frame.normal;
  const double g = m.projection.gap;
  const double g_reg = (g < 0 ? -1.0 : 1.0) * std::max(std::abs(g), smallest_gap);
  // N0^T e over the dofs: [R_s e, -R_b e]
  auto along = [&](const Eigen::Vector3d& e) {
    Eigen::VectorXd V(size);
    for (int a = 0; a < n_s; ++a)
      V.segment<3>(3 * a) = slave_values[a] * e;
    for (int b = 0; b < n_m; ++b)
      V.segment<3>(3 * (n_s + b)) = -m.values[b] * e;
    return V;
  };
  Eigen::Vector3d t1 = n.unitOrthogonal();
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  if (m.kink_direction >= 0) {
    T = m.projection.frame.tangents.col(m.kink_direction);
    t1 = (T - T.dot(n) * n).normalized();
  }
  const Eigen::Vector3d t2 = n.cross(t1);
  const Eigen::VectorXd V1 = along(t1), V2 = along(t2);
  Eigen::MatrixXd K = V1 * V1.transpose() + V2 * V2.transpose();
  if (m.kink_direction >= 0) {
    Eigen::VectorXd v = along(T);
    for (int b = 0; b < n_m; ++b)
      v.segment<3>(3 * (n_s + b)) += g * m.derivatives(b, m.kink_direction) * n;
    K -= v * v.transpose() / T.squaredNorm();
  }
  return K / g_reg;
}

} // namespace mortise
