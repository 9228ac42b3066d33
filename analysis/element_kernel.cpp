#include "analysis/element_kernel.hpp"

#include <array>

namespace mortise {

Eigen::Matrix3d deformation_gradient(const ElementGeometry& element, int q,
                                     const Eigen::MatrixXd& u_e) {
  return Eigen::Matrix3d::Identity() + u_e.transpose() * element.gradients[q];
}

bool element_residual_tangent(const ElementGeometry& element, const Material& material,
                              const Eigen::MatrixXd& u_e, Eigen::VectorXd& R, Eigen::MatrixXd* K) {
  const int n = element.basis.n_local();
  R.setZero(3 * n);
  // K(3a+i, 3b+k) = sum_q w sum_JL G_aJ A_iJkL G_bL: accumulated as the nine (n x n) blocks
  // K_ik = sum_q w G A_ik G^T. Both materials are hyperelastic (A_iJkL = A_kLiJ), so
  // K_ki = K_ik^T and only i <= k is computed.
  std::array<Eigen::MatrixXd, 9> blocks;
  if (K)
    for (int i = 0; i < 3; ++i)
      for (int k = i; k < 3; ++k)
        blocks[3 * i + k].setZero(n, n);
  Eigen::MatrixXd GA(n, 3);
  for (int q = 0; q < element.n_quadrature_points(); ++q) {
    const Eigen::MatrixXd& G = element.gradients[q]; // (n x 3) dR_a / dX_J
    const StressResponse s = stress_response(material, deformation_gradient(element, q, u_e));
    if (!s.valid)
      return false;
    const double w = element.weights[q];
    // R_(3a+i) = sum_J P_iJ G_aJ w
    R.reshaped(3, n).noalias() += w * s.P * G.transpose();
    if (!K)
      continue;
    for (int i = 0; i < 3; ++i)
      for (int k = i; k < 3; ++k) {
        GA.noalias() = w * G * s.A.block<3, 3>(3 * i, 3 * k);
        blocks[3 * i + k].noalias() += GA * G.transpose();
      }
  }
  if (K) {
    K->resize(3 * n, 3 * n);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        const Eigen::MatrixXd& block = i <= k ? blocks[3 * i + k] : blocks[3 * k + i];
        for (int b = 0; b < n; ++b)
          for (int a = 0; a < n; ++a)
            (*K)(3 * a + i, 3 * b + k) = i <= k ? block(a, b) : block(b, a);
      }
  }
  return true;
}

double element_energy(const ElementGeometry& element, const Material& material,
                      const Eigen::MatrixXd& u_e) {
  double energy = 0.0;
  for (int q = 0; q < element.n_quadrature_points(); ++q)
    energy += element.weights[q] *
              stress_response(material, deformation_gradient(element, q, u_e)).energy;
  return energy;
}

} // namespace mortise
