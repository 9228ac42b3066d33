#include "contact/master_surface.hpp"

#include "geometry/bspline_basis.hpp"
#include "geometry/error.hpp"

#include <algorithm>
#include <limits>
#include <map>

namespace mortise {
namespace {

template <class Map> [[noreturn]] void unknown_boundary(const std::string& name, const Map& known) {
  std::string names;
  for (const auto& entry : known)
    names += (names.empty() ? "" : ", ") + entry.first;
  throw Error("no boundary named \"" + name + "\"; the body has " + names);
}

} // namespace

std::vector<MasterPatch> master_patches(const MultiPatch& multipatch,
                                        const std::vector<std::vector<int>>& patch_nodes,
                                        const std::string& name) {
  const auto found = multipatch.boundaries.find(name);
  if (found == multipatch.boundaries.end())
    unknown_boundary(name, multipatch.boundaries);
  std::vector<MasterPatch> result;
  for (const PatchSide& s : found->second) {
    const NurbsPatch& patch = multipatch.patches[s.patch];
    MasterPatch m;
    m.reference = boundary(patch, s.side);
    if (!patch_nodes.empty())
      for (const int a : boundary_indices(patch, s.side))
        m.nodes.push_back(patch_nodes[s.patch][a]);
    result.push_back(std::move(m));
  }
  return result;
}

namespace {

/// The matrix T with P = T X: the Bernstein control points P of the polynomial quadrilateral
/// that interpolates the Lagrange nodes X (tensor product of the inverse of B_j(t_i)).
Eigen::MatrixXd lagrange_to_bezier(const LocalBasis& basis) {
  const int p = basis.degree[0];
  // At most 5 x 5 (order 4), without heap storage: a dynamic-size Eigen LU here would be the same
  // template instance as libgmsh's, built with another allocator (a bad free under ASan).
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 5, 5>;
  MORTISE_ASSERT(p <= 4);
  Small M(p + 1, p + 1);
  Eigen::MatrixXd B(1, p + 1);
  for (int i = 0; i <= p; ++i) {
    bernstein_derivatives(p, basis.lagrange_nodes[i], 0, B);
    M.row(i) = B.row(0);
  }
  const Small inverse = M.inverse();
  const int n = (p + 1) * (p + 1);
  Eigen::MatrixXd T(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      T(a, b) = inverse(a % (p + 1), b % (p + 1)) * inverse(a / (p + 1), b / (p + 1));
  return T;
}

} // namespace

std::vector<MasterFacet> lagrange_master_facets(const BodyDiscretization& mesh,
                                                const std::string& name) {
  const auto found = mesh.faces.find(name);
  if (found == mesh.faces.end())
    unknown_boundary(name, mesh.faces);
  std::vector<MasterFacet> facets;
  std::map<std::pair<int, int>, int> edge_count; // facets per edge (its corner nodes)
  auto edges = [](const MasterFacet& f) {
    const int p = f.basis.degree[0], n = p + 1;
    const std::array<int, 4> corner{f.nodes[0], f.nodes[p], f.nodes[n * n - 1], f.nodes[n * p]};
    std::array<std::pair<int, int>, 4> result;
    for (int e = 0; e < 4; ++e)
      result[e] = std::minmax(corner[e], corner[(e + 1) % 4]);
    return result;
  };
  for (const FaceGeometry& g : found->second) {
    MORTISE_ASSERT(g.basis.degree[1] == g.basis.degree[0] && !g.basis.is_nurbs());
    MasterFacet f{g.nodes, g.basis, {}, {}};
    f.to_bezier = facets.empty() || facets.back().basis.degree[0] != g.basis.degree[0]
                      ? lagrange_to_bezier(g.basis)
                      : facets.back().to_bezier;
    for (const auto& edge : edges(f))
      ++edge_count[edge];
    facets.push_back(std::move(f));
  }
  for (MasterFacet& f : facets) {
    const auto e = edges(f);
    for (int k = 0; k < 4; ++k)
      f.interior[k] = edge_count[e[k]] >= 2;
  }
  return facets;
}

MasterConfiguration::MasterConfiguration(const MasterSurface& master, const Eigen::VectorXd& x,
                                         const DofMap& dofs, double margin)
    : master_(master), margin_(margin) {
  for (const MasterPatch& p : master.patches) {
    ControlNet points = p.reference.control_points();
    if (!master.rigid())
      for (int a = 0; a < points.rows(); ++a)
        for (int i = 0; i < 3; ++i)
          points(a, i) += x[dofs.dof(master.body, p.nodes[a], i)];
    current_.emplace_back(p.reference.knot_vectors(), points, p.reference.weights());
    facets_.push_back(master_facets(current_.back(), margin));
    search_.emplace_back(facets_.back().boxes);
    for (const AxisAlignedBox& b : facets_.back().boxes)
      bounds_.extend(b);
  }
  if (master.facets.empty())
    return;
  for (const MasterFacet& f : master.facets) {
    const int p = f.basis.degree[0];
    ControlNet X(f.nodes.size(), 3);
    for (std::size_t a = 0; a < f.nodes.size(); ++a)
      for (int i = 0; i < 3; ++i)
        X(a, i) = master.reference_nodes(f.nodes[a], i) +
                  (master.rigid() ? 0.0 : x[dofs.dof(master.body, f.nodes[a], i)]);
    std::vector<double> knots(2 * (p + 1), 0.0);
    std::fill(knots.begin() + p + 1, knots.end(), 1.0);
    const KnotVector kv(p, knots);
    bezier_.emplace_back(std::vector<KnotVector>{kv, kv}, ControlNet(f.to_bezier * X));
    AxisAlignedBox box;
    for (int a = 0; a < X.rows(); ++a)
      box.extend(Eigen::Vector3d(bezier_.back().control_points().row(a).transpose()));
    box.lo.array() -= margin;
    box.hi.array() += margin;
    facet_boxes_.push_back(box);
    bounds_.extend(box);
  }
  facet_search_.emplace(facet_boxes_);
}

bool MasterConfiguration::meets(const AxisAlignedBox& box) const {
  return master_.plane.has_value() || bounds_.meets(box);
}

MasterPoint MasterConfiguration::project(const Eigen::Vector3d& x_s) const {
  MasterPoint result;
  if (master_.plane) {
    result.status = MasterPoint::Status::projected;
    result.projection = closest_point_projection(*master_.plane, x_s);
    return result;
  }
  if (!master_.facets.empty())
    return project_on_facets(x_s);
  int best_patch = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  bool any_outside = false, any_failed = false;
  for (std::size_t p = 0; p < current_.size(); ++p) {
    const std::vector<int> candidates = search_[p].candidates(x_s);
    if (candidates.empty())
      continue;
    // Initial guess: the nearest of 3 x 3 samples on the facets whose (not enlarged) boxes are
    // nearest to x_s.
    std::vector<std::pair<double, int>> by_distance;
    for (const int f : candidates) {
      const AxisAlignedBox& b = facets_[p].boxes[f];
      const Eigen::Vector3d lo = b.lo.array() + margin_, hi = b.hi.array() - margin_;
      by_distance.emplace_back((x_s - x_s.cwiseMax(lo).cwiseMin(hi)).squaredNorm(), f);
    }
    const std::size_t n_nearest = std::min<std::size_t>(4, by_distance.size());
    std::partial_sort(by_distance.begin(), by_distance.begin() + n_nearest, by_distance.end());
    ParametricPoint guess{0, 0, 0};
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < n_nearest; ++c) {
      const int f = by_distance[c].second;
      const std::array<double, 4>& box = facets_[p].parameter_boxes[f];
      for (const double s : {0.1, 0.5, 0.9})
        for (const double t : {0.1, 0.5, 0.9}) {
          const ParametricPoint xi{box[0] + s * (box[1] - box[0]), box[2] + t * (box[3] - box[2]),
                                   0};
          const double d = (evaluate(current_[p], xi) - x_s).squaredNorm();
          if (d < nearest) {
            nearest = d;
            guess = xi;
          }
        }
    }
    Projection projection;
    try {
      projection = closest_point_projection(current_[p], x_s, guess);
    } catch (const Error&) { // a degenerate frame: the projection fails
      projection.status = Projection::Status::failed;
    }
    if (projection.status == Projection::Status::outside)
      any_outside = true;
    if (projection.status == Projection::Status::failed)
      any_failed = true;
    if (projection.status != Projection::Status::converged)
      continue;
    const double distance = (x_s - projection.frame.point).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best_patch = static_cast<int>(p);
      result.projection = projection;
    }
  }
  if (best_patch < 0) {
    result.status = any_failed    ? MasterPoint::Status::failed
                    : any_outside ? MasterPoint::Status::outside
                                  : MasterPoint::Status::far;
    return result;
  }
  result.status = MasterPoint::Status::projected;
  if (!master_.rigid()) {
    const NurbsBasisValues basis = nurbs_basis(current_[best_patch], result.projection.xi, 1);
    const MasterPatch& patch = master_.patches[best_patch];
    for (const int a : basis.indices)
      result.nodes.push_back(patch.nodes[a]);
    result.values = basis.values;
    result.derivatives = basis.first;
  }
  return result;
}

MasterPoint MasterConfiguration::project_on_facets(const Eigen::Vector3d& x_s) const {
  MasterPoint result;
  const std::vector<int> candidates = facet_search_->candidates(x_s);
  if (candidates.empty())
    return result; // far
  int best = -1, best_edge = -1;
  double best_distance = std::numeric_limits<double>::infinity(),
         best_edge_distance = best_distance;
  Projection edge_projection;
  bool any_failed = false;
  // Nearest boxes first; a facet whose (not enlarged) box is farther than the best point found
  // cannot hold a nearer one (the convex hull property of its Bezier points).
  std::vector<std::pair<double, int>> by_distance;
  for (const int f : candidates) {
    const Eigen::Vector3d lo = facet_boxes_[f].lo.array() + margin_;
    const Eigen::Vector3d hi = facet_boxes_[f].hi.array() - margin_;
    by_distance.emplace_back((x_s - x_s.cwiseMax(lo).cwiseMin(hi)).norm(), f);
  }
  std::sort(by_distance.begin(), by_distance.end());
  for (const auto& [bound, f] : by_distance) {
    if (bound > std::min(best_distance, best_edge_distance))
      break;
    const NurbsPatch& facet = bezier_[f];
    Projection projection;
    try {
      projection = closest_point_projection(facet, x_s);
    } catch (const Error&) {
      projection.status = Projection::Status::failed;
    }
    if (projection.status == Projection::Status::failed) {
      any_failed = true;
      continue;
    }
    const double distance = (x_s - projection.frame.point).norm();
    if (projection.status == Projection::Status::converged) {
      if (distance < best_distance) {
        best_distance = distance;
        best = f;
        result.projection = projection;
      }
      continue;
    }
    // outside this facet: the clamped point lies on an edge; is that edge shared?
    const double u = projection.xi[0], v = projection.xi[1];
    const std::array<bool, 4> on_edge{v <= 0.0, u >= 1.0, v >= 1.0, u <= 0.0};
    bool interior = false;
    for (int e = 0; e < 4; ++e)
      interior = interior || (on_edge[e] && master_.facets[f].interior[e]);
    if (distance < best_edge_distance) { // the nearest point off every facet's interior
      best_edge_distance = distance;
      best_edge = interior ? f : -1; // on the master's own boundary: the point is outside
      edge_projection = projection;
    }
  }
  const bool edge_nearest = best_edge_distance < best_distance - 1e-14 * (1 + best_edge_distance);
  if (edge_nearest && best_edge < 0) {
    result.status = MasterPoint::Status::outside;
    return result;
  }
  if (edge_nearest) {
    // At a convex kink the gap is the distance to the edge point, along the line to it.
    best = best_edge;
    result.projection = edge_projection;
    result.projection.status = Projection::Status::converged;
    const Eigen::Vector3d d = x_s - edge_projection.frame.point;
    if (d.norm() > 0) {
      const double sign = d.dot(edge_projection.frame.normal) < 0 ? -1.0 : 1.0;
      result.projection.gap = sign * d.norm();
      result.projection.frame.normal = sign * d.normalized();
      result.projection.frame.curvature.setZero();
    }
  }
  if (best < 0) {
    result.status = any_failed ? MasterPoint::Status::failed : MasterPoint::Status::outside;
    return result;
  }
  result.status = MasterPoint::Status::projected;
  if (!master_.rigid()) {
    const MasterFacet& m = master_.facets[best];
    evaluate_local_basis(m.basis, result.projection.xi, result.values, result.derivatives);
    result.nodes = m.nodes;
  }
  return result;
}

} // namespace mortise
