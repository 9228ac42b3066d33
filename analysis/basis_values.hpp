#pragma once
// The one evaluator of an element's local basis (deal.II's FEValues is the model): a LocalBasis
// on the reference box [0, 1]^dim, NURBS through the Bezier extraction or Lagrange on its
// reference nodes, evaluated at the points of a tensor Gauss rule with what the caller asks for
// (BasisUpdate), or at one parametric point. The discretization's volume and face elements, the
// contact slave's facets and the Lagrange masters all evaluate through it.
//
// NURBS: R = diag(w_e) C_e B / (w_e . C_e B), B the Bernstein polynomials on [0, 1]^dim (Borden
// et al. 2011, eq. (22)-(23) of the paper for the quotient rule). Local functions are ordered
// with the first direction fastest (bezier_extraction.hpp, lagrange_mesh.hpp).

#include "geometry/nurbs_patch.hpp"
#include "geometry/quadrature.hpp"

#include <Eigen/Dense>
#include <array>
#include <vector>

namespace mortise {

/// The local basis of one element (volume or face) on the reference box [0, 1]^dim.
struct LocalBasis {
  int dimension = 3;
  std::array<int, 3> degree{1, 1, 1};
  /// NURBS faces: C_e (n_local x n_local); empty for volume elements and Lagrange
  Eigen::MatrixXd extraction;
  /// NURBS volume elements: C_e's Kronecker factors C_2 (x) C_1 (x) C_0, one per direction
  /// (p_d+1 x p_d+1), so that the B-splines are products of 1D extractions; else empty.
  std::array<Eigen::MatrixXd, 3> extraction_factors;
  Eigen::VectorXd weights;            ///< NURBS: w_e (n_local)
  std::vector<double> lagrange_nodes; ///< Lagrange: reference node coordinates (one direction)
  int n_local() const;
  bool is_nurbs() const { return extraction.size() > 0 || extraction_factors[0].size() > 0; }
};

/// A tensor product of 1D rules on [0, 1]^dimension, its points numbered with the first
/// direction fastest. The directions past `dimension` hold one point at 0 of weight 1.
struct TensorRule {
  int dimension = 3;
  std::array<QuadratureRule, 3> directions;
  int n_points() const;
  ParametricPoint point(int q) const;
  double weight(int q) const; ///< the product of the 1D weights
};

/// n[d] Gauss-Legendre points in direction d < dimension.
TensorRule tensor_gauss_rule(int dimension, const std::array<int, 3>& n);

/// What basis_values computes at the rule's points (deal.II's UpdateFlags); combine with |.
enum BasisUpdate : unsigned {
  update_values = 1u << 0,                 ///< R_a
  update_parametric_derivatives = 1u << 1, ///< dR_a/dt
  update_gradients = 1u << 2,              ///< volumes: dR_a/dX = dR_a/dt (dX/dt)^-1
  update_points = 1u << 3,                 ///< X = R_a X_a
  update_measure = 1u << 4, ///< Gauss weight times det(dX/dt) (volume) or |X_,s x X_,t| (face)
  update_normals = 1u << 5, ///< faces: Gauss weight times X_,s x X_,t
};

/// The basis at the rule's points; a member is filled only if its flag was asked for.
struct BasisValues {
  Eigen::MatrixXd values;                  ///< (n_q x n_local) R_a
  std::vector<Eigen::MatrixXd> parametric; ///< n_q matrices (n_local x dim): dR_a/dt_d
  Eigen::MatrixXd gradients;               ///< (n_local x 3 n_q): dR_a/dX_J in column 3 q + J
  Eigen::MatrixXd points;                  ///< (n_q x 3) X
  Eigen::VectorXd measure;                 ///< (n_q)
  Eigen::MatrixXd normals;                 ///< (n_q x 3), not unit
};

/// The local basis of an element whose nodes are at the rows of `X` (n_local x 3; needed only
/// for update_gradients, update_points, update_measure and update_normals) at the points of
/// `rule`, whose dimension must be the basis's. A NURBS volume element takes its B-splines as
/// products of the 1D extracted Bernstein polynomials, N_d = C_d B_d, per 1D point of the rule.
/// Throws if update_gradients or update_measure meets a volume point with det(dX/dt) <= 0 (an
/// inverted or left-handed geometry).
BasisValues basis_values(const LocalBasis& basis, const TensorRule& rule, unsigned update,
                         const Eigen::MatrixXd& X = {});

/// The basis at one parametric point t: values (n_local) and derivatives with respect to the
/// reference coordinates (n_local x dim). basis_values evaluates faces with it point by point.
void evaluate_local_basis(const LocalBasis& basis, const ParametricPoint& t,
                          Eigen::VectorXd& values, Eigen::MatrixXd& derivatives);

} // namespace mortise
