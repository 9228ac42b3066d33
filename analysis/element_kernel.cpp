#include "analysis/element_kernel.hpp"

namespace mortise {

Eigen::Matrix3d deformation_gradient(const ElementGeometry& element, int q,
                                     const Eigen::MatrixXd& u_e) {
  return Eigen::Matrix3d::Identity() + u_e.transpose() * element.gradients[q];
}

bool element_residual_tangent(const ElementGeometry& element, const Material& material,
                              const Eigen::MatrixXd& u_e, Eigen::VectorXd& R, Eigen::MatrixXd* K) {
  const int n = element.basis.n_local();
  R.setZero(3 * n);
  if (K)
    K->setZero(3 * n, 3 * n);
  Eigen::MatrixXd B(9, 3 * n);
  for (int q = 0; q < element.n_quadrature_points(); ++q) {
    const Eigen::MatrixXd& G = element.gradients[q]; // (n x 3) dR_a / dX_J
    const StressResponse s = stress_response(material, deformation_gradient(element, q, u_e));
    if (!s.valid)
      return false;
    const double w = element.weights[q];
    // R_(3a+i) = sum_J P_iJ G_aJ w
    R.reshaped(3, n).noalias() += w * s.P * G.transpose();
    if (K) {
      // B(3i+J, 3a+i) = G_aJ
      B.setZero();
      for (int a = 0; a < n; ++a)
        for (int i = 0; i < 3; ++i)
          B.block<3, 1>(3 * i, 3 * a + i) = G.row(a).transpose();
      K->noalias() += w * (B.transpose() * (s.A * B));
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
