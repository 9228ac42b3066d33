#pragma once
// The analysis view of a body (formulation.md sect. 1, "Bezier extraction"): elements with a local
// basis on the reference cube, their nodes (control points for NURBS, nodes for Lagrange), and the
// reference-configuration geometry at every quadrature point, computed once and kept.
//
// NURBS elements use the Bezier extraction: R = diag(w_e) C_e B / (w_e . C_e B), B the Bernstein
// polynomials on [0, 1]^dim; Lagrange elements use Lagrange polynomials on their reference nodes.
// Either way the analysis sees one thing. Local functions are ordered with the first direction
// fastest (bezier_extraction.hpp, lagrange_mesh.hpp).

#include "geometry/lagrange_mesh.hpp"
#include "geometry/multipatch.hpp"

#include <map>
#include <string>
#include <vector>

namespace mortise {

/// Gauss points per direction of an element of degree p in that direction.
enum class QuadratureChoice {
  p_plus_1, ///< p + 1: exact for the mass matrix of affine elements, the cheap choice
  two_p     ///< 2p (at least 2): what the paper uses
};
int quadrature_points(QuadratureChoice choice, int degree);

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

/// Values (n_local) and derivatives with respect to the reference coordinates (n_local x dim).
void evaluate_local_basis(const LocalBasis& basis, const ParametricPoint& t,
                          Eigen::VectorXd& values, Eigen::MatrixXd& derivatives);

/// A volume element with its quadrature data in the reference configuration.
struct ElementGeometry {
  std::vector<int> nodes; ///< body node of each local function
  LocalBasis basis;
  int region = 0;            ///< patch, or physical volume for a .msh
  Eigen::MatrixXd values;    ///< (n_q x n_local) R_a at the quadrature points
  Eigen::MatrixXd gradients; ///< (n_local x 3 n_q): dR_a / dX_J in column 3 q + J
  Eigen::VectorXd weights;   ///< (n_q) Gauss weight times det(dX/dt) > 0
  Eigen::MatrixXd points;    ///< (n_q x 3) X at the quadrature points
  int n_quadrature_points() const { return static_cast<int>(weights.size()); }
  /// (n_local x 3) dR_a / dX at point q
  auto gradient(int q) const { return gradients.middleCols<3>(3 * q); }
};

/// A boundary face element (a face of a volume element on a named boundary).
struct FaceGeometry {
  std::vector<int> nodes;
  LocalBasis basis;
  int element = 0;         ///< the volume element it bounds
  Eigen::MatrixXd values;  ///< (n_q x n_local)
  Eigen::MatrixXd normals; ///< (n_q x 3) outward unit normal times Gauss weight times area Jacobian
  Eigen::MatrixXd points;  ///< (n_q x 3) X at the quadrature points
  Eigen::MatrixXd tangents;                 ///< (n_q x 6) dX/ds, dX/dt at the quadrature points
  std::vector<Eigen::MatrixXd> derivatives; ///< n_q matrices (n_local x 2): dR_a/ds, dR_a/dt
  Eigen::VectorXd gauss_weights;            ///< (n_q) weights of the reference rule
  int n_quadrature_points() const { return static_cast<int>(points.rows()); }
};

struct BodyDiscretization {
  ControlNet reference_nodes; ///< (n_nodes x 3) control points or Lagrange nodes
  std::vector<ElementGeometry> elements;
  std::map<std::string, std::vector<FaceGeometry>> faces; ///< named boundaries
  bool nurbs = true;
  int n_nodes() const { return static_cast<int>(reference_nodes.rows()); }
  /// Body nodes on a named boundary (sorted, unique); throws naming the boundary if unknown.
  std::vector<int> boundary_nodes(const std::string& name) const;
};

/// The bytes that discretize() and the assembly of the body's tangent will take, estimated from
/// the model before anything is allocated: the quadrature data of every element (values and
/// gradients of its local functions, weights, points), the tangent's nonzeros (at most
/// 9 prod(2 p_d + 1) per node, 12 bytes each) and the place of every pair of an element's nodes
/// in it (2 bytes). `lagrange_order` > 0: the model converted to Lagrange elements of that order.
double estimated_bytes(const MultiPatch& model, QuadratureChoice choice, int lagrange_order = 0);
double estimated_bytes(const LagrangeMesh& mesh, QuadratureChoice choice);

/// The most bytes a body's estimate may reach (default: the machine's physical memory); the
/// scene reader refuses a body past it before discretizing.
double& memory_limit();

/// NURBS body: control points shared across conforming interfaces (global_control_points).
/// Throws if a quadrature point has det(dX/dt) <= 0 (an inverted or left-handed patch).
BodyDiscretization discretize(const MultiPatch& multipatch, QuadratureChoice choice);
/// Lagrange body.
BodyDiscretization discretize(const LagrangeMesh& mesh, QuadratureChoice choice);

} // namespace mortise
