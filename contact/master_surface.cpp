#include "contact/master_surface.hpp"

#include "geometry/error.hpp"

#include <algorithm>
#include <limits>

namespace mortise {

std::vector<MasterPatch> master_patches(const MultiPatch& multipatch,
                                        const std::vector<std::vector<int>>& patch_nodes,
                                        const std::string& name) {
  const auto found = multipatch.boundaries.find(name);
  if (found == multipatch.boundaries.end()) {
    std::string known;
    for (const auto& [n, sides] : multipatch.boundaries)
      known += (known.empty() ? "" : ", ") + n;
    throw Error("no boundary named \"" + name + "\" (known: " + known + ")");
  }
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
  }
}

MasterPoint MasterConfiguration::project(const Eigen::Vector3d& x_s) const {
  MasterPoint result;
  if (master_.plane) {
    result.status = MasterPoint::Status::projected;
    result.projection = closest_point_projection(*master_.plane, x_s);
    return result;
  }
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

} // namespace mortise
