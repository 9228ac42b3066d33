#pragma once
// LagrangeMesh: C0 Lagrange hexahedra of order p = 1..4 and their boundary quadrilaterals, the
// discretization the paper compares NURBS against (formulation.md sect. 1, "Lagrange conversion").
//
// Layout: element e has (p+1)^3 nodes, connectivity[e (p+1)^3 + a] with the local tensor index
// a = i + (p+1)(j + (p+1)k), i fastest, node i of a direction at reference coordinate nodes[i] in
// [0, 1]. A boundary quadrilateral has (p+1)^2 nodes in the same tensor order along the two face
// directions of boundary(patch, side) (nurbs_patch.hpp), so its normal points out of the body.
// Writers permute these to VTK's and gmsh's own orders. Nodes on conforming interfaces are
// shared, and nodes on patch sides that coincide (a collapsed pole, a seam) are welded into one.

#include "geometry/multipatch.hpp"

#include <map>
#include <string>
#include <vector>

namespace mortise {

enum class NodePlacement {
  equispaced,   ///< t_i = i / p (what VTK's and gmsh's Lagrange cells assume)
  gauss_lobatto ///< Gauss-Lobatto-Legendre points (better conditioned for p >= 3)
};

/// The p + 1 reference node coordinates in [0, 1], increasing.
std::vector<double> lagrange_nodes(int order, NodePlacement placement);

/// Lagrange polynomials on `nodes` and their derivatives at t: (n_derivatives + 1) x (p + 1),
/// row k the k-th derivatives (k <= 2).
void lagrange_basis(const std::vector<double>& nodes, double t, int n_derivatives,
                    Eigen::Ref<Eigen::MatrixXd> values);

struct BoundaryQuads {
  std::vector<int> connectivity; ///< (p+1)^2 node indices per quadrilateral
  std::vector<int> element;      ///< the hexahedron each quadrilateral bounds
  std::vector<Side> side;        ///< which side of that hexahedron's reference cube
  int size() const { return static_cast<int>(element.size()); }
};

struct LagrangeMesh {
  int order = 1;
  NodePlacement placement = NodePlacement::equispaced;
  ControlNet nodes;                      ///< (n_nodes x 3)
  std::vector<int> connectivity;         ///< (p+1)^3 node indices per hexahedron, tensor order
  std::vector<int> element_patch;        ///< source patch (or physical volume) of each hexahedron
  std::vector<std::string> region_names; ///< name of each patch / physical volume, may be empty
  std::map<std::string, BoundaryQuads> boundaries;

  int nodes_per_element() const { return (order + 1) * (order + 1) * (order + 1); }
  int nodes_per_face() const { return (order + 1) * (order + 1); }
  int n_elements() const { return static_cast<int>(element_patch.size()); }
  int n_nodes() const { return static_cast<int>(nodes.rows()); }
  const int* element_nodes(int e) const { return connectivity.data() + e * nodes_per_element(); }
};

/// How to convert a multipatch.
struct LagrangeConversion {
  int order = 2;
  NodePlacement placement = NodePlacement::equispaced;
  /// Matched resolution (the paper's comparisons): instead of one hexahedron per NURBS element,
  /// m = max(1, floor((n - 1) / order)) hexahedra per direction, n the number of control points in
  /// that direction: the finest Lagrange mesh with no more nodes per direction (m p + 1) than the
  /// NURBS model has control points. For N2 with n_e C^1 elements (n = n_e + 2) and L2 this is
  /// floor((n_e + 1) / 2): half the elements, as in the paper's blocks.
  /// The new element boundaries follow the NURBS breakpoints (interpolated in element index), so a
  /// graded mesh stays graded.
  bool matched = false;
  /// With matched: apply the rule only to the two directions along this named boundary (the
  /// contact surface); the third direction keeps the NURBS elements. Empty: all directions.
  std::string matched_surface;
};

/// Every element (non-zero knot span box, or matched box) becomes one C0 Lagrange hexahedron whose
/// nodes are points of the exact NURBS map. Nodes are shared between neighbouring elements and
/// across conforming interfaces; named boundaries become boundary quadrilaterals.
LagrangeMesh to_lagrange(const MultiPatch& multipatch, const LagrangeConversion& conversion);

/// The point of hexahedron e at reference coordinates t in [0, 1]^3 (isoparametric map).
Eigen::Vector3d lagrange_point(const LagrangeMesh& mesh, int element, const ParametricPoint& t);

/// What `mortise info` says of a mesh: its volume (Gauss-Legendre, p + 1 points per direction)
/// and the range of det dx/dt over those points (det J scaled to the unit cube), with the
/// elements where it is not positive.
struct LagrangeMeshStatistics {
  double volume = 0.0;
  double min_det_j = 0.0, max_det_j = 0.0;
  int inverted_elements = 0;
  Eigen::Vector3d low = Eigen::Vector3d::Zero(), high = Eigen::Vector3d::Zero(); ///< of the nodes
};
LagrangeMeshStatistics mesh_statistics(const LagrangeMesh& mesh);

} // namespace mortise
