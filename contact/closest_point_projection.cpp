#include "contact/closest_point_projection.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mortise {

SurfaceFrame surface_frame(const NurbsPatch& surface, const ParametricPoint& xi) {
  MORTISE_ASSERT(surface.parametric_dimension() == 2);
  const PatchDerivatives d = evaluate_derivatives(surface, xi, 2);
  SurfaceFrame frame;
  frame.point = d.point;
  frame.tangents = d.first;
  frame.metric = frame.tangents.transpose() * frame.tangents;
  const Eigen::Vector3d cross = frame.tangents.col(0).cross(frame.tangents.col(1));
  MORTISE_CHECK(cross.norm() > 1e-14 * frame.metric.trace(), "the master surface is degenerate at ("
                                                                 << xi[0] << ", " << xi[1]
                                                                 << "): its tangents are parallel");
  frame.normal = cross.normalized();
  frame.inverse_metric = frame.metric.inverse();
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      frame.curvature(a, b) = d.second.col(2 * a + b).dot(frame.normal);
  return frame;
}

namespace {

ParametricPoint nearest_sample(const NurbsPatch& master, const Eigen::Vector3d& x_s) {
  ParametricPoint best{0, 0, 0};
  double best_distance = std::numeric_limits<double>::infinity();
  std::array<std::vector<double>, 2> samples;
  for (int d = 0; d < 2; ++d) {
    const std::vector<double> breaks = master.knot_vector(d).unique_knots();
    for (std::size_t e = 0; e + 1 < breaks.size(); ++e)
      for (const double t : {0.1, 0.5, 0.9})
        samples[d].push_back(breaks[e] + t * (breaks[e + 1] - breaks[e]));
  }
  for (const double v : samples[1])
    for (const double u : samples[0]) {
      const double distance = (evaluate(master, {u, v, 0}) - x_s).squaredNorm();
      if (distance < best_distance) {
        best_distance = distance;
        best = {u, v, 0};
      }
    }
  return best;
}

/// The Newton step A dxi = f of the projection (11), or with A not positive definite (far from
/// a curved surface) a scaled gradient step; with a bound active, along the free direction only
/// (not both active).
Eigen::Vector2d projection_step(const Eigen::Matrix2d& A, const Eigen::Vector2d& f,
                                const std::array<bool, 2>& active) {
  Eigen::Vector2d step = Eigen::Vector2d::Zero();
  if (!active[0] && !active[1]) {
    Eigen::LLT<Eigen::Matrix2d> llt(A);
    if (llt.info() == Eigen::Success)
      return llt.solve(f);
    return f / A.diagonal().cwiseAbs().maxCoeff();
  }
  const int b = active[0] ? 1 : 0;
  step[b] = A(b, b) > 0 ? f[b] / A(b, b) : f[b] / std::abs(A(b, b) + 1e-300);
  return step;
}

} // namespace

Projection closest_point_projection(const NurbsPatch& master, const Eigen::Vector3d& x_s,
                                    const ProjectionSettings& settings) {
  return closest_point_projection(master, x_s, nearest_sample(master, x_s), settings);
}

Projection closest_point_projection(const NurbsPatch& master, const Eigen::Vector3d& x_s,
                                    const ParametricPoint& initial_guess,
                                    const ProjectionSettings& settings) {
  MORTISE_CHECK(master.parametric_dimension() == 2,
                "a master surface has 2 parametric directions, this patch has "
                    << master.parametric_dimension());
  const std::array<double, 2> lo{master.knot_vector(0).first() - settings.extension[0],
                                 master.knot_vector(1).first() - settings.extension[2]};
  const std::array<double, 2> hi{master.knot_vector(0).last() + settings.extension[1],
                                 master.knot_vector(1).last() + settings.extension[3]};
  auto clamp = [&](Eigen::Vector2d xi) {
    for (int a = 0; a < 2; ++a)
      xi[a] = std::clamp(xi[a], lo[a], hi[a]);
    return xi;
  };
  const auto [box_lo, box_hi] = bounding_box(master);
  const double scale = (box_hi - box_lo).norm() + x_s.norm();
  const double limit = 0.5 * std::max(hi[0] - lo[0], hi[1] - lo[1]);
  Eigen::Vector2d xi = clamp({initial_guess[0], initial_guess[1]});
  Projection result;
  auto finish = [&](bool on_bound) {
    result.xi = {xi[0], xi[1], 0};
    result.frame = surface_frame(master, result.xi);
    result.gap = (x_s - result.frame.point).dot(result.frame.normal);
    result.status = on_bound ? Projection::Status::outside : Projection::Status::converged;
    return result;
  };
  for (int iteration = 0; iteration < settings.max_iterations; ++iteration) {
    result.iterations = iteration + 1;
    const PatchDerivatives d = evaluate_derivatives(master, {xi[0], xi[1], 0}, 2);
    const Eigen::Vector3d r = x_s - d.point;
    // f_alpha = tau_alpha . (x_s - x_m) (3); df/dxi = r . x_,ab - m_ab = -A_ab (11)
    const Eigen::Vector2d f = d.first.transpose() * r;
    Eigen::Matrix2d A = d.first.transpose() * d.first;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        A(a, b) -= r.dot(d.second.col(2 * a + b));
    // A bound is active where xi sits on it and f pushes out of the domain.
    std::array<bool, 2> active{false, false};
    bool balanced = true;
    for (int a = 0; a < 2; ++a) {
      active[a] = (xi[a] <= lo[a] && f[a] < 0) || (xi[a] >= hi[a] && f[a] > 0);
      if (!active[a] && std::abs(f[a]) > settings.tolerance * d.first.col(a).norm() * scale)
        balanced = false;
    }
    const bool on_bound = active[0] || active[1];
    if (balanced)
      return finish(on_bound);
    Eigen::Vector2d step = projection_step(A, f, active);
    if (step.norm() > limit)
      step *= limit / step.norm();
    // Backtrack until the distance or |f| decreases. (Near the solution the distance is flat to
    // round-off, so |f|, which is first order there, decides; on a bound only the free
    // components of f count: the one pushing out of the domain stays.)
    const Eigen::Vector2d free_mask(active[0] ? 0.0 : 1.0, active[1] ? 0.0 : 1.0);
    auto acceptable = [&](const Eigen::Vector2d& candidate) {
      const PatchDerivatives c = evaluate_derivatives(master, {candidate[0], candidate[1], 0}, 1);
      const Eigen::Vector3d rc = x_s - c.point;
      const Eigen::Vector2d fc = c.first.transpose() * rc;
      return rc.squaredNorm() < r.squaredNorm() ||
             fc.cwiseProduct(free_mask).norm() < f.cwiseProduct(free_mask).norm();
    };
    Eigen::Vector2d next = clamp(xi + step);
    for (int k = 0; k < 40 && !acceptable(next); ++k) {
      step *= 0.5;
      next = clamp(xi + step);
    }
    if (next == xi)
      break; // no progress: failed
    xi = next;
  }
  result.xi = {xi[0], xi[1], 0};
  result.status = Projection::Status::failed;
  return result;
}

Projection closest_point_projection(const RigidPlane& plane, const Eigen::Vector3d& x_s) {
  Projection result;
  result.status = Projection::Status::converged;
  result.iterations = 0;
  const Eigen::Vector3d n = plane.normal.normalized();
  const Eigen::Vector3d t1 = n.unitOrthogonal();
  const Eigen::Vector3d t2 = n.cross(t1);
  result.gap = (x_s - plane.point).dot(n);
  result.frame.point = x_s - result.gap * n;
  result.frame.tangents << t1, t2;
  result.frame.metric = Eigen::Matrix2d::Identity();
  result.frame.inverse_metric = Eigen::Matrix2d::Identity();
  result.frame.normal = n;
  const Eigen::Vector3d local = result.frame.point - plane.point;
  result.xi = {local.dot(t1), local.dot(t2), 0};
  return result;
}

} // namespace mortise
