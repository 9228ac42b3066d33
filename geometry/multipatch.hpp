#pragma once
// MultiPatch: several NURBS patches with named boundaries and conforming interfaces.
//
// An interface joins side `first.side` of patch `first.patch` to side `second.side` of patch
// `second.patch`, in G+Smo's convention: direction_map[d] is the direction of the second patch that
// runs along direction d of the first, and orientation[d] says whether both run the same way (for
// the normal direction: true when the two sides are of opposite kind, min against max).
// Conforming means: the same number of control points along the face, the same (possibly reversed)
// knot vectors, and coinciding control points and weights.

#include "geometry/nurbs_patch.hpp"

#include <map>
#include <string>
#include <vector>

namespace mortise {

struct PatchSide {
  int patch = 0;
  Side side = Side::u_min;
  bool operator==(const PatchSide&) const = default;
};

struct Interface {
  PatchSide first;
  PatchSide second;
  std::array<int, 3> direction_map{0, 1, 2};
  std::array<bool, 3> orientation{true, true, true};
};

struct MultiPatch {
  std::vector<NurbsPatch> patches;
  /// Optional patch names ("" where none was given), one per patch.
  std::vector<std::string> patch_names;
  /// Named sets of boundary sides, e.g. "outer" -> {(0, w_max)}.
  std::map<std::string, std::vector<PatchSide>> boundaries;
  std::vector<Interface> interfaces;

  int parametric_dimension() const {
    return patches.empty() ? 0 : patches.front().parametric_dimension();
  }
  int n_control_points() const;
  int n_elements() const;
};

/// Throws mortise::Error unless every patch has the same dimension, every boundary and interface
/// names an existing patch and side, and every interface is conforming to `tolerance`.
void check_multipatch(const MultiPatch& multipatch, double tolerance);

/// True if the interface is conforming (see above), coordinates compared to `tolerance`.
bool is_conforming(const MultiPatch& multipatch, const Interface& interface, double tolerance);

/// Conforming interfaces found by comparing control points of all pairs of sides not yet in an
/// interface (a patch may meet itself: a closed ring). Returns the new ones only.
std::vector<Interface> detect_interfaces(const MultiPatch& multipatch, double tolerance);

/// A length scale of the model (bounding box diagonal of all control points) for tolerances.
double model_size(const MultiPatch& multipatch);

/// One number per distinct control point of the model: control points joined by an interface get
/// the same number, and so are control points on sides of their patches that coincide (to 1e-10
/// of the model's size: welded): a collapsed pole or edge is one point. Returns, per patch, the
/// global number of each local control point; numbers run 0..n_global-1 in order of first
/// appearance (patch by patch, first direction fastest).
std::vector<std::vector<int>> global_control_points(const MultiPatch& multipatch, int& n_global);

/// The sign of det(dX/dxi) of a volume patch at 3 x 3 x 3 points inside every element: +1 if
/// positive at all (right-handed), -1 if negative at all (left-handed), 0 if it changes sign or
/// vanishes there (a folded or degenerate patch; collapsed sides such as a pole are not sampled).
/// Surfaces and curves: +1.
int orientation(const NurbsPatch& patch);

/// Makes every left-handed volume patch right-handed by reversing its direction w (an exact
/// reparametrization): its w_min and w_max swap in the boundaries and the interfaces, and an
/// interface's orientation along that direction flips. Returns the patches reversed.
std::vector<int> reorient_left_handed(MultiPatch& multipatch);

/// Sides that are in no interface.
std::vector<PatchSide> free_sides(const MultiPatch& multipatch);

} // namespace mortise
