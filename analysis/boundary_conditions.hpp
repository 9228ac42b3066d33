#pragma once
// Boundary conditions and loads as functions of the run's pseudo-time t in [0, 1] (a step k of n
// ends at t = k / n unless steps are cut back).

#include "analysis/assembly.hpp"

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mortise {

/// Piecewise linear in t through (t_k, f_k); constant beyond the ends. ramp(): 0 -> 1 on [0, 1].
struct TimeFunction {
  std::vector<std::pair<double, double>> points{{0.0, 0.0}, {1.0, 1.0}};
  double operator()(double t) const;
  static TimeFunction ramp() { return {}; }
  static TimeFunction constant(double value) { return {{{0.0, value}, {1.0, value}}}; }
};

/// u_component = value f(t) at the given nodes of a body (a face, or every node). A `hold` (a
/// fixed component or a symmetry plane) keeps the component at 0; otherwise it is a motion.
struct DisplacementCondition {
  int body = 0;
  std::vector<int> nodes;
  int component = 0;
  double value = 0.0;
  TimeFunction f;
  bool hold = false;
  std::string face;  ///< the named boundary the nodes are of (empty: every node of the body)
  std::string label; ///< names the condition in errors (e.g. the scene file and entry)
};

/// A rigid motion of the given nodes: u = c + Q(angle f_rotation(t)) (X - c) - X +
/// f_translation(t) T, Q the rotation about `axis` through c (the paper's rotating block).
struct RigidMotionCondition {
  int body = 0;
  std::vector<int> nodes;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double angle = 0.0;
  TimeFunction f_translation, f_rotation;
  std::string face;
  std::string label;
};

/// Loads on a named face, dead (in the reference configuration):
/// pressure p (traction -p N), traction t, or q per unit area projected on the plane normal to d
/// (traction q |N . d| d: its resultant is q times the projected area, in direction d).
struct FaceLoad {
  enum class Kind { pressure, traction, projected } kind = Kind::pressure;
  int body = 0;
  std::string face;
  double magnitude = 0.0;                           ///< p or q
  Eigen::Vector3d vector = Eigen::Vector3d::Zero(); ///< t, or the direction d (unit)
  TimeFunction f;
  bool follower = false;
};

/// Body force per unit reference volume.
struct BodyForce {
  int body = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  TimeFunction f;
};

struct LoadCase {
  std::vector<DisplacementCondition> displacements;
  std::vector<RigidMotionCondition> rigid_motions;
  std::vector<FaceLoad> face_loads;
  std::vector<BodyForce> body_forces;
};

/// The prescribed dofs at time t: a flag per dof and the prescribed values (n_dofs each). Motions
/// on the same dof add up (a displacement, then a rigid motion with its own time functions).
void prescribed_dofs(const std::vector<Body>& bodies, const DofMap& dofs, const LoadCase& loads,
                     double t, std::vector<char>& constrained, Eigen::VectorXd& values);

/// Throws an Error naming both conditions where a hold and a motion constrain the same component
/// of the same node (a motion would silently be cancelled, or the hold broken).
void check_conditions(const std::vector<Body>& bodies, const LoadCase& loads);

/// The reaction on a set of constrained dofs: the sum of R_int + R_contact - f_ext there, per
/// component (only the constrained components are meaningful), and optionally the moment
/// sum (x_A - c) x R_A about a point c, x_A the current positions of the nodes.
struct ReactionGroup {
  std::string name;
  int body = 0;
  std::vector<int> dofs; ///< global dofs, each once
  std::optional<Eigen::Vector3d> moment_center;
  /// The moment centre moves with the mean displacement of the group's nodes (a torque about
  /// the axis of a block that slides and turns), instead of staying fixed in space.
  bool moment_center_follows = false;
  /// Report the oscillation of the history from this time on (the sliding part of ironing).
  std::optional<double> oscillation_from;
};

struct Reaction {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  std::array<bool, 3> constrained{false, false, false}; ///< components among the group's dofs
  std::optional<Eigen::Vector3d> moment;
};

/// `out_of_balance` and `u`: per dof of the system (displacements first).
Reaction reaction(const ReactionGroup& group, const std::vector<Body>& bodies, const DofMap& dofs,
                  const Eigen::VectorXd& out_of_balance, const Eigen::VectorXd& u);

/// The default reaction groups: one per (body, face) that carries a condition, in the order of
/// the conditions, with the dofs its conditions constrain; a dof constrained on two faces is
/// counted in the first only, so the groups add up to the total reaction.
std::vector<ReactionGroup> face_reaction_groups(const std::vector<Body>& bodies,
                                                const LoadCase& loads);

/// External dead loads at time t (n_dofs); follower pressures are left out.
Eigen::VectorXd external_forces(const std::vector<Body>& bodies, const DofMap& dofs,
                                const LoadCase& loads, double t);

bool has_follower_loads(const LoadCase& loads);

/// Follower pressures at time t and displacement u: f_a = -p int R_a (x_s x x_t) ds dt on the
/// deformed face, added to f. If `tangent` is given, -df/du (the load stiffness, not symmetric in
/// general) is added to it: it belongs to the tangent of r = R_int - f.
void add_follower_loads(const std::vector<Body>& bodies, const DofMap& dofs, const LoadCase& loads,
                        double t, const Eigen::VectorXd& u, Eigen::VectorXd& f,
                        SystemAssembler* tangent);

} // namespace mortise
