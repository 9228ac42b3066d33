#pragma once
// NurbsPatch: a NURBS curve, surface or volume in 3D space (paper eqs. (22)-(25)).
//
// Layout: control points are numbered with the first parametric direction fastest:
//   A = i_0 + n_0 (i_1 + n_1 i_2),
// which is also the order of G+Smo's coefs. control_points() is (n_control_points x 3), row A is
// point A; weights() has one positive entry per control point. A patch is a value: refinement and
// extraction return new patches.
//
// Boundary orientation: boundary(patch, side) of a volume is a surface whose normal
// d/ds x d/dt points out of the volume (for a patch with positive Jacobian determinant). Its
// parametric directions are the two remaining ones in cyclic order (u: (v, w), v: (w, u),
// w: (u, v)) on the max side, swapped on the min side. A boundary curve of a surface runs
// counter-clockwise about the surface normal (region on its left). Edges of a volume are the
// boundary curves of its faces.

#include "geometry/knot_vector.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace mortise {

using ControlNet = Eigen::Matrix<double, Eigen::Dynamic, 3>;
/// Homogeneous control points (w x, w y, w z, w), one row per control point.
using HomogeneousNet = Eigen::Matrix<double, Eigen::Dynamic, 4>;
/// A parametric point; entries beyond the patch's parametric dimension are ignored.
using ParametricPoint = std::array<double, 3>;

/// The sides of a parametric box, numbered as in G+Smo (west, east, south, north, front, back).
enum class Side { u_min = 1, u_max = 2, v_min = 3, v_max = 4, w_min = 5, w_max = 6 };

inline int side_direction(Side side) {
  return (static_cast<int>(side) - 1) / 2;
}
inline bool side_is_max(Side side) {
  return (static_cast<int>(side) - 1) % 2 == 1;
}
inline Side make_side(int direction, bool is_max) {
  return static_cast<Side>(2 * direction + (is_max ? 2 : 1));
}
/// "u_min", ..., "w_max".
std::string side_name(Side side);
/// Inverse of side_name; throws mortise::Error for an unknown name.
Side side_from_name(const std::string& name);

/// The bounds of a patch's data: weights in [1 / max_weight, max_weight] and coordinates of at
/// most max_coordinate in magnitude, so that the homogeneous coordinates w x and every rational
/// basis R = w N / (w . N), its derivatives and refinements stay finite numbers.
inline constexpr double max_weight = 1e100;
inline constexpr double max_coordinate = 1e100;

class NurbsPatch {
public:
  NurbsPatch() = default;
  /// Validates: 1..3 knot vectors, n_0 n_1 n_2 rows of control points, finite coordinates,
  /// positive weights.
  NurbsPatch(std::vector<KnotVector> knot_vectors, ControlNet control_points,
             Eigen::VectorXd weights);
  /// A B-spline patch (all weights 1).
  NurbsPatch(std::vector<KnotVector> knot_vectors, ControlNet control_points);
  /// From homogeneous control points (w x, w y, w z, w).
  static NurbsPatch from_homogeneous(std::vector<KnotVector> knot_vectors,
                                     const HomogeneousNet& homogeneous);

  int parametric_dimension() const { return static_cast<int>(knot_vectors_.size()); }
  const KnotVector& knot_vector(int direction) const { return knot_vectors_[direction]; }
  const std::vector<KnotVector>& knot_vectors() const { return knot_vectors_; }
  int degree(int direction) const { return knot_vectors_[direction].degree(); }
  /// Control points in one direction (1 for directions beyond the dimension).
  int n_basis(int direction) const;
  int n_control_points() const { return static_cast<int>(control_points_.rows()); }
  /// Number of elements (non-zero knot span boxes).
  int n_elements() const;
  int n_elements(int direction) const;

  const ControlNet& control_points() const { return control_points_; }
  const Eigen::VectorXd& weights() const { return weights_; }
  bool is_rational() const;
  HomogeneousNet homogeneous() const;

  /// Global control point index of the tensor index (i_0, i_1, i_2).
  int index(int i0, int i1 = 0, int i2 = 0) const {
    return i0 + n_basis(0) * (i1 + n_basis(1) * i2);
  }

  bool operator==(const NurbsPatch& other) const;

private:
  std::vector<KnotVector> knot_vectors_;
  ControlNet control_points_;
  Eigen::VectorXd weights_;
};

/// Rational basis functions R_A and their parametric derivatives at one point
/// (paper eq. (22)-(23); quotient rule of The NURBS Book eq. (4.8), generalised to 3 directions).
struct NurbsBasisValues {
  /// Global control point index of each of the n_local non-zero functions (first direction
  /// fastest).
  std::vector<int> indices;
  Eigen::VectorXd values; ///< (n_local) R_A
  Eigen::MatrixXd first;  ///< (n_local x dim) dR_A / dxi_d
  Eigen::MatrixXd second; ///< (n_local x dim*dim) d2R_A / dxi_d dxi_e in column d*dim + e
};

/// Evaluates the non-zero rational basis functions and derivatives of order <= n_derivatives
/// (0, 1 or 2) at xi. Outside the domain: the end spans' polynomials, extrapolated.
NurbsBasisValues nurbs_basis(const NurbsPatch& patch, const ParametricPoint& xi, int n_derivatives);
/// As above, into a caller-owned result (no allocation once it is sized).
void nurbs_basis(const NurbsPatch& patch, const ParametricPoint& xi, int n_derivatives,
                 NurbsBasisValues& result);

/// The point x(xi) of the patch.
Eigen::Vector3d evaluate(const NurbsPatch& patch, const ParametricPoint& xi);

struct PatchDerivatives {
  Eigen::Vector3d point;
  Eigen::Matrix<double, 3, Eigen::Dynamic> first;  ///< (3 x dim) dx/dxi_d: the Jacobian
  Eigen::Matrix<double, 3, Eigen::Dynamic> second; ///< (3 x dim*dim) d2x/dxi_d dxi_e, col d*dim+e
};
PatchDerivatives evaluate_derivatives(const NurbsPatch& patch, const ParametricPoint& xi,
                                      int n_derivatives);
/// The Jacobian dx/dxi (3 x dim).
Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian(const NurbsPatch& patch,
                                                  const ParametricPoint& xi);

/// The patch with its parametric directions reordered: new direction k is old direction order[k].
NurbsPatch permute_directions(const NurbsPatch& patch, const std::vector<int>& order);
/// The patch with direction d reversed (knots reflected in the domain, control points reversed).
NurbsPatch reverse_direction(const NurbsPatch& patch, int direction);
/// The (dim-1)-patch of control points with tensor index i_d = index (no reordering).
NurbsPatch fix_direction(const NurbsPatch& patch, int direction, int index);
/// A boundary face (volume) or boundary curve (surface) with the orientation stated above.
NurbsPatch boundary(const NurbsPatch& patch, Side side);
/// Global control point indices of side `side`, in the order of the control points of
/// boundary(patch, side).
std::vector<int> boundary_indices(const NurbsPatch& patch, Side side);

/// Axis-aligned bounding box of the control points (which contains the patch): (min, max).
std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box(const NurbsPatch& patch);

} // namespace mortise
