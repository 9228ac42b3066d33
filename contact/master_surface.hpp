#pragma once
// The master (mortar) side of a contact pair: a rigid analytic plane, a rigid NURBS surface (no
// unknowns), or NURBS faces of a deformable body. In the current configuration it answers one
// question for a slave point: where is its closest point projection, and which master control
// points (with which basis values and derivatives) carry it.

#include "analysis/assembly.hpp"
#include "contact/closest_point_projection.hpp"
#include "contact/contact_search.hpp"

#include <optional>
#include <string>
#include <vector>

namespace mortise {

struct MasterPatch {
  NurbsPatch reference;   ///< the surface in the reference configuration (for ever, if rigid)
  std::vector<int> nodes; ///< body node of every surface control point (empty: rigid)
};

struct MasterSurface {
  std::string name;
  std::optional<RigidPlane> plane; ///< a rigid analytic plane, or else the patches
  int body = -1;                   ///< the deformable master body, or -1 for a rigid master
  std::vector<MasterPatch> patches;
  bool rigid() const { return body < 0; }
};

/// The faces of boundary `name` of a NURBS multipatch, outward, with their body nodes
/// (`patch_nodes`: per patch, the body node of each control point). Throws naming the boundary.
std::vector<MasterPatch> master_patches(const MultiPatch& multipatch,
                                        const std::vector<std::vector<int>>& patch_nodes,
                                        const std::string& name);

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
};

/// The master surface in a configuration: current control points and the search hierarchy of
/// its facets (boxes enlarged by `margin`). Built anew whenever the configuration changes.
class MasterConfiguration {
public:
  /// x: the system's unknowns (displacements by `dofs`).
  MasterConfiguration(const MasterSurface& master, const Eigen::VectorXd& x, const DofMap& dofs,
                      double margin);
  /// Closest point projection of x_s: over the candidate facets' patches, each patch as a whole
  /// (initial guess: the nearest of 3 x 3 samples of the candidate facets); the nearest
  /// converged projection wins.
  MasterPoint project(const Eigen::Vector3d& x_s) const;

private:
  const MasterSurface& master_;
  double margin_ = 0.0;
  std::vector<NurbsPatch> current_;
  std::vector<MasterFacets> facets_;
  std::vector<BoundingVolumeHierarchy> search_;
};

} // namespace mortise
