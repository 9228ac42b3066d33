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

} // namespace mortise
