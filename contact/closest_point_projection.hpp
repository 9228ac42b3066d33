#pragma once
// Stage 2 of the contact pipeline (search -> projection -> enforcement): the closest point
// projection of a slave point onto a master surface (formulation.md sect. 3, the paper's
// eqs. (3), (4), (11)), with the surface frame at the projection.

#include "geometry/nurbs_patch.hpp"

#include <Eigen/Dense>

#include <array>

namespace mortise {

/// The master surface's frame at a parametric point: tau_alpha = x_m,alpha, the metric
/// m_ab = tau_a . tau_b and its inverse, the unit normal n = tau_1 x tau_2 / |tau_1 x tau_2| and
/// the curvature k_ab = x_m,ab . n.
struct SurfaceFrame {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 2> tangents = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix2d metric = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d inverse_metric = Eigen::Matrix2d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Matrix2d curvature = Eigen::Matrix2d::Zero();
};

/// The frame of a NURBS surface patch at xi (throws mortise::Error at a degenerate point, where
/// the tangents are parallel).
SurfaceFrame surface_frame(const NurbsPatch& surface, const ParametricPoint& xi);

struct ProjectionSettings {
  int max_iterations = 30;
  /// converged when |f_alpha| <= tolerance |tau_alpha| (size of the master + |x_s|)
  double tolerance = 1e-14;
  /// How far xi may go beyond u_min, u_max, v_min, v_max (parametric units): the surface
  /// continued by its end spans' polynomials (a master piece across an edge it shares with
  /// another piece). A projection there is `converged`.
  std::array<double, 4> extension{0.0, 0.0, 0.0, 0.0};
};

struct Projection {
  enum class Status {
    converged, ///< f_alpha = 0 inside the parameter domain (with its extension)
    outside,   ///< the closest point lies on the domain boundary with f pointing out: the slave
               ///< point does not project onto this master (the rule of formulation.md sect. 5)
    failed     ///< no convergence (counted, never silently accepted)
  };
  Status status = Status::failed;
  ParametricPoint xi{0, 0, 0};
  double gap = 0.0; ///< g_N = (x_s - x_m) . n, eq. (4): positive when open
  SurfaceFrame frame;
  int iterations = 0;
};

/// Projects x_s onto the whole patch (not element by element): Newton on
/// f_alpha = tau_alpha . (x_s - x_m(xi)) = 0 (3), whose Jacobian is -A_ab, A_ab = m_ab - g_N k_ab
/// (11). Steps are safeguarded (A not positive definite: a gradient step; the step limited to a
/// fraction of the domain; backtracking on the distance) and stay inside the parameter domain.
/// The initial guess, if not given, is the nearest of a grid of points per element.
Projection closest_point_projection(const NurbsPatch& master, const Eigen::Vector3d& x_s,
                                    const ProjectionSettings& settings = {});
Projection closest_point_projection(const NurbsPatch& master, const Eigen::Vector3d& x_s,
                                    const ParametricPoint& initial_guess,
                                    const ProjectionSettings& settings = {});

/// A rigid analytic plane through `point` with unit outward `normal` (the Hertz master).
struct RigidPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};
/// Projection onto the plane: always converges; the frame's tangents are an orthonormal pair with
/// tau_1 x tau_2 = n, zero curvature.
Projection closest_point_projection(const RigidPlane& plane, const Eigen::Vector3d& x_s);

} // namespace mortise
