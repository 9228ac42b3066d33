#pragma once
// The rigid-body motions of a body that its prescribed dofs leave free. A rigid motion
// u(X) = t + w x (X - c) is reproduced exactly by moving every node (Lagrange) or control point
// (NURBS: affine invariance) by the same formula, so it is free when it vanishes at every
// prescribed dof of the body: the null space of the (prescribed dofs x 6) matrix C of the six
// unit motions at those dofs. Without another stage that couples the bodies (contact), a free
// motion is a null space of the stiffness: a linear solve then returns an arbitrary offset
// along it, where a factorization does not report it.

#include "analysis/assembly.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace mortise {

/// One free rigid motion: the translation t, the rotation w (unit motion: |(t, w L)| = 1 with L
/// the body's size), and a point of the rotation's axis (where w != 0).
struct RigidMotion {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();
  /// "translation along x", "rotation about (0, 0, 1) through (0.5, 0.5, 0)".
  std::string describe() const;
};

/// The free rigid motions of body `body` (a basis of them, at most 6) given the prescribed dofs
/// (`constrained`: a flag per dof of `dofs`).
std::vector<RigidMotion> free_rigid_motions(const std::vector<Body>& bodies, int body,
                                            const DofMap& dofs,
                                            const std::vector<char>& constrained);

} // namespace mortise
