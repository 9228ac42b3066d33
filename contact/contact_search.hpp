#pragma once
// Stage 1 of the contact pipeline (search -> projection -> enforcement): candidate master facets
// for slave points from a bounding volume hierarchy of the current master facets.
//
// A facet is one element (non-zero knot span box) of a master surface. Its box is the bounding box
// of its rational Bezier control points (the convex hull property: the facet lies inside),
// enlarged by the search margin. When a deformable master moves, the facets' boxes are computed
// anew with the extraction kept and the hierarchy is refitted (its tree kept, every node's box
// the union of its children's); a query whose box meets no facet box costs one descent.

#include "geometry/bezier_extraction.hpp"
#include "geometry/nurbs_patch.hpp"

#include <Eigen/Core>

#include <vector>

namespace mortise {

struct AxisAlignedBox {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  void extend(const Eigen::Vector3d& x) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  void extend(const AxisAlignedBox& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  bool meets(const AxisAlignedBox& b) const {
    return (lo.array() <= b.hi.array()).all() && (b.lo.array() <= hi.array()).all();
  }
  bool contains(const Eigen::Vector3d& x) const {
    return (lo.array() <= x.array()).all() && (x.array() <= hi.array()).all();
  }
};

/// The facets of a master surface: per element its parametric box and enlarged bounding box.
struct MasterFacets {
  BezierExtraction extraction; ///< of the surface (the same in every configuration)
  std::vector<AxisAlignedBox> boxes;
  std::vector<std::array<double, 4>> parameter_boxes; ///< (u0, u1, v0, v1) per facet
};
MasterFacets master_facets(const NurbsPatch& surface, double margin);
/// The facets' boxes of `surface` in a new configuration (the same knots as when `facets` was
/// made): the bounding boxes of its elements' Bezier points, enlarged by the margin.
void update_facet_boxes(MasterFacets& facets, const NurbsPatch& surface, double margin);

class BoundingVolumeHierarchy {
public:
  explicit BoundingVolumeHierarchy(std::vector<AxisAlignedBox> boxes);
  /// The same boxes moved: keeps the tree, recomputes every node's box bottom-up (as many boxes,
  /// in the same order, as at construction).
  void refit(std::vector<AxisAlignedBox> boxes);
  /// Indices of the boxes that contain x (increasing).
  std::vector<int> candidates(const Eigen::Vector3d& x) const;
  /// Indices of the boxes that meet `box` (increasing).
  std::vector<int> candidates(const AxisAlignedBox& box) const;
  int size() const { return static_cast<int>(boxes_.size()); }

private:
  struct Node {
    AxisAlignedBox box;
    int left = -1, right = -1; ///< children, or -1 for a leaf
    int first = 0, count = 0;  ///< a leaf's range in order_
  };
  int build(int first, int count);
  std::vector<AxisAlignedBox> boxes_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

} // namespace mortise
