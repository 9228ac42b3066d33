#pragma once
// The contact kinematics of one slave point against its projection on the master (formulation.md
// sect. 3 and 6): the vectors of (32) over the local unknowns and the second variation of the
// normal gap, the geometric tangent (70)-(71).

#include "contact/master_surface.hpp"

#include <vector>

namespace mortise {

/// N, T_alpha, N_alpha of (32) over `dofs` (the slave point's dofs, then the master's):
/// delta g_N = N . delta u (7), tau_alpha . (delta x_s - delta x_m) = T_alpha . delta u,
/// -n . delta x_m,alpha = N_alpha . delta u.
struct ContactKinematics {
  std::vector<int> dofs;
  Eigen::VectorXd N, T1, T2, N1, N2;
};

/// slave_values: R^s_a of the slave point's functions, whose dofs (3 per function) are
/// slave_dofs; the master functions are those of `m` (none for a rigid master).
ContactKinematics contact_kinematics(const Eigen::VectorXd& slave_values,
                                     const std::vector<int>& slave_dofs, const MasterPoint& m,
                                     int master_body, const DofMap& dofs);

/// Delta delta g_N as a symmetric matrix over the kinematics' dofs (see the .cpp for the signs).
Eigen::MatrixXd gap_second_variation(const ContactKinematics& v, const SurfaceFrame& frame,
                                     double gap);

/// Delta delta g_N of a slave point at a convex kink of a C0 master (MasterPoint::kink), over
/// the same dofs as contact_kinematics: g = s |d|, d = x_s - x_e, n = d / g, x_e = C(eta) the
/// nearest point of the kink's edge curve C (a corner: a fixed point). With N0 du = dx_s - dx_m
/// (the master point held at eta), T = C', t1 = T / |T|, t2 = n x t1, V_k = N0^T t_k and
/// v = N0^T T + g M^T n (M du = sum R_b,eta dx_b):
///   K = (V_1 V_1^T + V_2 V_2^T - v v^T / a) / g,   a = |T|^2 - g n . C'' ~ |T|^2
/// (the term g n . C'' is dropped: it is of the order of g against |T|^2); at a corner
/// K = (V_1 V_1^T + V_2 V_2^T) / g. The distance to an edge is not smooth where it vanishes, so
/// 1/g is taken at |g| >= `smallest_gap` (the tangent is exact beyond).
Eigen::MatrixXd kink_second_variation(const Eigen::VectorXd& slave_values, const MasterPoint& m,
                                      double smallest_gap);

} // namespace mortise
