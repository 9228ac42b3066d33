#pragma once
// The slave (non-mortar) side of a contact pair, integrated in the reference configuration
// (formulation.md sect. 5): a facet is one face element (a non-zero knot span box of a NURBS
// slave, or one quadrilateral of a Lagrange slave) with n_g x n_g Gauss points and no
// segmentation. The constraints live at the slave control points (nodes): one multiplier each.

#include "analysis/discretization.hpp"

#include <string>
#include <vector>

namespace mortise {

struct SlaveFacet {
  std::vector<int>
      points; ///< slave control point (index into SlaveSurface::nodes) per local function
  Eigen::MatrixXd values;   ///< (n_g^2 x n_local) R_A at the Gauss points
  Eigen::VectorXd weights;  ///< (n_g^2) Gauss weight times the reference area Jacobian
  Eigen::MatrixXd points_x; ///< (n_g^2 x 3) reference position X of the Gauss points
};

struct SlaveSurface {
  int body = 0;
  std::string face;
  int n_gauss = 6;
  std::vector<int> nodes; ///< body node of every slave control point A
  std::vector<SlaveFacet> facets;
  Eigen::VectorXd areas; ///< A_A = int R_A dGamma_0 (40), computed once
  int n_points() const { return static_cast<int>(nodes.size()); }
  /// The largest diagonal of a facet's reference bounding box.
  double largest_facet = 0.0;
};

/// The slave surface of the named boundary `face` of a body (index `body` in the system), with
/// n_gauss x n_gauss Gauss points per facet. Throws naming the face if it does not exist.
SlaveSurface slave_surface(const BodyDiscretization& mesh, int body, const std::string& face,
                           int n_gauss);

} // namespace mortise
