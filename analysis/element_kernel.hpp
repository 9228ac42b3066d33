#pragma once
// The element kernel of the solid (total Lagrangian): a pure function of the element's reference
// geometry, its material and its nodal displacements.
//   R_e = int B^T P dV,  K_e = int B^T A B dV,
// with F = I + sum_a u_a (x) dR_a/dX and B mapping nodal displacements to dF. Local dofs are
// ordered node by node: 3 a + i.

#include "analysis/discretization.hpp"
#include "analysis/materials.hpp"

namespace mortise {

/// Fills R (3 n_local) and, if K is given, K (3 n_local square). u_e is (n_local x 3). Returns
/// false (and leaves R and K unspecified) if the material is invalid at a quadrature point.
bool element_residual_tangent(const ElementGeometry& element, const Material& material,
                              const Eigen::MatrixXd& u_e, Eigen::VectorXd& R, Eigen::MatrixXd* K);

/// The deformation gradient at quadrature point q.
Eigen::Matrix3d deformation_gradient(const ElementGeometry& element, int q,
                                     const Eigen::MatrixXd& u_e);

/// The element's strain energy int W dV.
double element_energy(const ElementGeometry& element, const Material& material,
                      const Eigen::MatrixXd& u_e);

} // namespace mortise
