#pragma once
// The master (mortar) side of a contact pair: a rigid analytic plane, a rigid NURBS surface (no
// unknowns), or NURBS faces of a deformable body. In the current configuration it answers one
// question for a slave point: where is its closest point projection, and which master control
// points (with which basis values and derivatives) carry it.

#include "analysis/discretization.hpp"
#include "contact/closest_point_projection.hpp"
#include "contact/contact_search.hpp"
#include "core/dof_map.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace mortise {

/// A C1 piece of a NURBS master face: the face cut at its C0 lines (interior knots of
/// multiplicity >= p, every knot line of a trilinear body). Its basis is the face's basis
/// restricted to the piece, on the face's own control points.
struct MasterPatch {
  NurbsPatch reference;   ///< the surface in the reference configuration (for ever, if rigid)
  std::vector<int> nodes; ///< body node of every surface control point (empty: rigid)
  /// Edges v = v_min, u = u_max, v = v_max, u = u_min that the piece shares with another piece
  /// (a C0 line of its face, or an interface with another patch): the master goes on there.
  std::array<bool, 4> interior{};
};

/// One quadrilateral of a C0 Lagrange master (a face element of a Lagrange body).
struct MasterFacet {
  std::vector<int> nodes;         ///< body node of every local function
  LocalBasis basis;               ///< Lagrange, on [0, 1]^2
  Eigen::MatrixXd to_bezier;      ///< P = T X: the Bezier points of the same polynomial map
  std::array<bool, 4> interior{}; ///< edges v = 0, u = 1, v = 1, u = 0 shared with another facet
};

struct MasterSurface {
  std::string name;
  std::optional<RigidPlane> plane;  ///< a rigid analytic plane, or else the patches or facets
  int body = -1;                    ///< the deformable master body, or -1 for a rigid master
  std::vector<MasterPatch> patches; ///< NURBS: whole patches
  std::vector<MasterFacet> facets;  ///< Lagrange: facets, C0 across their edges
  ControlNet reference_nodes;       ///< Lagrange: the body's nodes in the reference configuration
  bool rigid() const { return body < 0; }
};

/// The facets of boundary `name` of a Lagrange body, with their Bezier maps and shared edges.
/// Throws naming the boundary.
std::vector<MasterFacet> lagrange_master_facets(const BodyDiscretization& mesh,
                                                const std::string& name);

/// The faces of boundary `name` of a NURBS multipatch, outward, cut into their C1 pieces, with
/// their body nodes (`patch_nodes`: per patch, the body node of each control point; empty for a
/// rigid master) and shared edges. Throws naming the boundary.
std::vector<MasterPatch> master_patches(const MultiPatch& multipatch,
                                        const std::vector<std::vector<int>>& patch_nodes,
                                        const std::string& name);

/// The piece (NURBS) or facet (Lagrange) of a master that carried a slave point, and where.
struct MasterPiece {
  int index = -1; ///< -1: none
  ParametricPoint xi{0, 0, 0};
};

/// The projection of one slave point and the master basis that carries it.
struct MasterPoint {
  enum class Status {
    projected, ///< a converged projection inside a master surface
    outside,   ///< the closest point is on the master's boundary: the point does not project
    far,       ///< no master facet within the search margin
    failed     ///< the projection did not converge (counted)
  };
  Status status = Status::far;
  Projection projection;
  std::vector<int> nodes;      ///< body nodes of the master functions not zero there (rigid: none)
  Eigen::VectorXd values;      ///< R^m_b
  Eigen::MatrixXd derivatives; ///< (n x 2) R^m_b,alpha
  bool kink = false;           ///< on an edge between two pieces (a convex kink of the master)
  int kink_direction = -1;     ///< the parametric direction along the kink's edge (-1: a corner)
  MasterPiece piece;           ///< the piece or facet that carries the projection
};

/// The master surface in a configuration: current control points and the search hierarchy of
/// its facets (boxes enlarged by `margin`). Built once; a deformable master is moved to each new
/// configuration with update() (the extraction and the hierarchy's tree kept, its boxes refitted).
class MasterConfiguration {
public:
  /// x: the system's unknowns (displacements by `dofs`).
  MasterConfiguration(const MasterSurface& master, const Eigen::VectorXd& x, const DofMap& dofs,
                      double margin);
  /// The configuration x of a deformable master: current control points, facet boxes, the
  /// hierarchies refitted.
  void update(const Eigen::VectorXd& x, const DofMap& dofs);
  /// Closest point projection of x_s. NURBS: over the candidate facets' C1 pieces, each piece as
  /// a whole (initial guess: the nearest of 3 x 3 samples of the candidate facets). Lagrange:
  /// facet by facet over the candidates. Either way the projection crosses the C0 edges between
  /// pieces or facets: the nearest projection inside a piece wins, unless the nearest point lies
  /// on an edge between two pieces (outside both, at a convex kink of the C0 surface): then that
  /// edge point is the projection, the gap its signed distance and the normal the direction to
  /// x_s (no curvature).
  ///
  /// Hysteresis across C0 edges: with `previous` (the piece that carried this slave point at the
  /// last evaluation), the point stays on that piece, continued across the edges it shares with
  /// other pieces (its end spans' polynomials), as long as its projection there lies within
  /// `reach` (a distance) of the piece's own domain; only beyond that does the nearest piece take
  /// over. A point near a kink then sees one smooth surface while Newton converges, instead of a
  /// normal and a basis that jump whenever it crosses the bisector of the kink.
  MasterPoint project(const Eigen::Vector3d& x_s, const MasterPiece& previous = {},
                      double reach = 0.0) const;

  /// Whether a slave point in `box` could have a candidate facet at all (false: the boxes of
  /// every master facet, enlarged by the margin, miss it). A rigid plane meets everything.
  bool meets(const AxisAlignedBox& box) const;

private:
  /// current_, facets_' boxes, bezier_, facet_boxes_ and bounds_ at x (their sizes set).
  void place(const Eigen::VectorXd& x, const DofMap& dofs);
  MasterPoint project_on_facets(const Eigen::Vector3d& x_s) const;
  /// The projection onto `previous` continued across its shared edges, if it lies within `reach`
  /// of the piece's domain (else status `far`).
  MasterPoint project_on_previous(const Eigen::Vector3d& x_s, const MasterPiece& previous,
                                  double reach) const;
  /// The master basis at the projection onto piece (or facet) `index`.
  void add_basis(int index, MasterPoint& result) const;

  const MasterSurface& master_;
  double margin_ = 0.0;
  std::vector<NurbsPatch> current_;
  std::vector<MasterFacets> facets_;
  std::vector<BoundingVolumeHierarchy> search_;
  /// Lagrange facets as Bezier patches in the current configuration (the same polynomial map)
  std::vector<NurbsPatch> bezier_;
  std::vector<AxisAlignedBox> facet_boxes_;
  std::optional<BoundingVolumeHierarchy> facet_search_;
  AxisAlignedBox bounds_; ///< of all enlarged facet boxes
};

} // namespace mortise
