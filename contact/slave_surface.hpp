#pragma once
// The slave (non-mortar) side of a contact pair, integrated in the reference configuration
// (formulation.md sect. 5): a facet is one face element (a non-zero knot span box of a NURBS
// slave, or one quadrilateral of a Lagrange slave) with n_g x n_g Gauss points and no
// segmentation. The constraints live at the slave control points (nodes): one multiplier each.
//
// The multiplier functions Phi_A are the R_A (formulation.md sect. 4), except at a collapsed
// edge of a NURBS facet (a pole, where the control points of a row are welded into one node P):
// there R_P's area is tiny (a sliver of the first element, h^2/30 of it at degree 4) and its
// multiplier, fixed by a weighted gap over that sliver, spikes (+133% on the coarse N4 Hertz
// mesh). P gets no multiplier function; its R_P is shared among the next row, the ring B:
// Phi_B = R_B + R_P rho_B, rho_B = R_B / sum_ring R (a function along the row only: R_B and the
// ring's sum share the factor across it). The Phi still sum to one, so the pressure a constant
// multiplier field gives is unchanged; P's multiplier equation keeps lambda_P = 0. (The
// modification of the multiplier space at cross points of mortar methods, Wohlmuth 2000;
// Brivadis et al. 2015 for isogeometric mortars.)

#include "analysis/discretization.hpp"

#include <map>
#include <string>
#include <vector>

namespace mortise {

/// A collapsed edge of a facet: the local functions of the welded row and of the next row (its
/// ring), both ordered along the row, which runs in parametric direction `along`.
struct PoleRow {
  std::vector<int> pole, ring;
  int along = 0;
};

struct SlaveFacet {
  std::vector<int>
      points; ///< slave control point (index into SlaveSurface::nodes) per local function
  LocalBasis basis;
  std::vector<PoleRow> poles;
  Eigen::MatrixXd values;      ///< (n_g^2 x n_local) R_A at the Gauss points
  Eigen::MatrixXd multipliers; ///< (n_g^2 x n_local) Phi_A at the Gauss points (above)
  Eigen::VectorXd weights;     ///< (n_g^2) Gauss weight times the reference area Jacobian
  Eigen::MatrixXd points_x;    ///< (n_g^2 x 3) reference position X of the Gauss points
};

struct SlaveSurface {
  int body = 0;
  std::string face;
  int n_gauss = 6;
  std::vector<int> nodes; ///< body node of every slave control point A
  std::vector<SlaveFacet> facets;
  Eigen::VectorXd areas; ///< A_A = int Phi_A dGamma_0 (40), computed once
  /// Per pole P (no multiplier function): the control points of its ring, sorted.
  std::map<int, std::vector<int>> pole_rings;
  int n_points() const { return static_cast<int>(nodes.size()); }
  /// The largest diagonal of a facet's reference bounding box.
  double largest_facet = 0.0;
};

/// Phi_A at the parametric point t of the facet (n_local, the columns of `points`).
Eigen::VectorXd multiplier_functions(const SlaveFacet& facet, const ParametricPoint& t);

/// The slave surface of the named boundary `face` of a body (index `body` in the system), with
/// n_gauss x n_gauss Gauss points per facet. Throws naming the face if it does not exist.
SlaveSurface slave_surface(const BodyDiscretization& mesh, int body, const std::string& face,
                           int n_gauss);

} // namespace mortise
