#include "contact/master_surface.hpp"

#include "core/error.hpp"
#include "geometry/bspline_basis.hpp"
#include "geometry/c1_pieces.hpp"

#include <algorithm>
#include <cmath>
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
    const NurbsPatch face = boundary(patch, s.side);
    const std::vector<int> face_indices = boundary_indices(patch, s.side);
    for (auto& [piece, indices] : c1_pieces(face)) {
      MasterPatch m;
      m.reference = std::move(piece);
      if (!patch_nodes.empty())
        for (const int a : indices)
          m.nodes.push_back(patch_nodes[s.patch][face_indices[a]]);
      result.push_back(std::move(m));
    }
  }
  // Shared edges: the same two corner points (a piece's corners are control points).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const MasterPatch& m : result) {
    lo = lo.cwiseMin(m.reference.control_points().colwise().minCoeff().transpose());
    hi = hi.cwiseMax(m.reference.control_points().colwise().maxCoeff().transpose());
  }
  const double tolerance = 1e-9 * std::max(1e-300, (hi - lo).norm());
  using Corner = std::array<long long, 3>;
  auto corner = [&](const NurbsPatch& piece, int i, int j) {
    const Eigen::Vector3d x = piece.control_points().row(piece.index(i, j)).transpose();
    return Corner{std::llround((x[0] - lo[0]) / tolerance),
                  std::llround((x[1] - lo[1]) / tolerance),
                  std::llround((x[2] - lo[2]) / tolerance)};
  };
  auto edges = [&](const NurbsPatch& piece) {
    const int nu = piece.n_basis(0) - 1, nv = piece.n_basis(1) - 1;
    const std::array<Corner, 4> c{corner(piece, 0, 0), corner(piece, nu, 0), corner(piece, nu, nv),
                                  corner(piece, 0, nv)};
    std::array<std::pair<Corner, Corner>, 4> e;
    for (int k = 0; k < 4; ++k)
      e[k] = std::minmax(c[k], c[(k + 1) % 4]);
    return e;
  };
  std::map<std::pair<Corner, Corner>, int> edge_count;
  for (const MasterPatch& m : result)
    for (const auto& e : edges(m.reference))
      ++edge_count[e];
  for (MasterPatch& m : result) {
    const auto e = edges(m.reference);
    for (int k = 0; k < 4; ++k)
      m.interior[k] = edge_count[e[k]] >= 2;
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
    : master_(master), margin_(margin), bezier_(master.facets.size()),
      facet_boxes_(master.facets.size()) {
  // What the configuration does not change: the pieces' knots, extraction and parameter boxes.
  for (const MasterPatch& p : master.patches) {
    current_.push_back(p.reference);
    facets_.push_back(master_facets(p.reference, margin));
  }
  place(x, dofs);
  for (const MasterFacets& f : facets_)
    search_.emplace_back(f.boxes);
  if (!master.facets.empty())
    facet_search_.emplace(facet_boxes_);
}

void MasterConfiguration::update(const Eigen::VectorXd& x, const DofMap& dofs) {
  MORTISE_ASSERT(!master_.rigid());
  place(x, dofs);
  for (std::size_t p = 0; p < facets_.size(); ++p)
    search_[p].refit(facets_[p].boxes);
  if (facet_search_)
    facet_search_->refit(facet_boxes_);
}

void MasterConfiguration::place(const Eigen::VectorXd& x, const DofMap& dofs) {
  const MasterSurface& master = master_;
  bounds_ = AxisAlignedBox{};
  for (std::size_t k = 0; k < master.patches.size(); ++k) {
    const MasterPatch& p = master.patches[k];
    ControlNet points = p.reference.control_points();
    if (!master.rigid())
      for (int a = 0; a < points.rows(); ++a)
        for (int i = 0; i < 3; ++i)
          points(a, i) += x[dofs.dof(master.body, p.nodes[a], i)];
    current_[k] = NurbsPatch(p.reference.knot_vectors(), points, p.reference.weights());
    update_facet_boxes(facets_[k], current_[k], margin_);
    for (const AxisAlignedBox& b : facets_[k].boxes)
      bounds_.extend(b);
  }
  for (std::size_t k = 0; k < master.facets.size(); ++k) {
    const MasterFacet& f = master.facets[k];
    const int p = f.basis.degree[0];
    ControlNet X(f.nodes.size(), 3);
    for (std::size_t a = 0; a < f.nodes.size(); ++a)
      for (int i = 0; i < 3; ++i)
        X(a, i) = master.reference_nodes(f.nodes[a], i) +
                  (master.rigid() ? 0.0 : x[dofs.dof(master.body, f.nodes[a], i)]);
    std::vector<double> knots(2 * (p + 1), 0.0);
    std::fill(knots.begin() + p + 1, knots.end(), 1.0);
    const KnotVector kv(p, knots);
    bezier_[k] = NurbsPatch(std::vector<KnotVector>{kv, kv}, ControlNet(f.to_bezier * X));
    AxisAlignedBox box;
    for (int a = 0; a < X.rows(); ++a)
      box.extend(Eigen::Vector3d(bezier_[k].control_points().row(a).transpose()));
    box.lo.array() -= margin_;
    box.hi.array() += margin_;
    facet_boxes_[k] = box;
    bounds_.extend(box);
  }
}

bool MasterConfiguration::meets(const AxisAlignedBox& box) const {
  return master_.plane.has_value() || bounds_.meets(box);
}

namespace {

/// The nearest of the projections onto several pieces (or facets) of a master surface that is
/// C0 across their shared edges.
struct NearestProjection {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  Projection projection;
  int edge = -1; ///< the piece whose clamped point on a shared edge is nearest (-1: none, or on
                 ///< the master's own boundary)
  double edge_distance = std::numeric_limits<double>::infinity();
  Projection edge_projection;
  int edge_direction = -1; ///< the parametric direction along that edge (-1: a corner)
  bool any_failed = false;

  double nearest() const { return std::min(best_distance, edge_distance); }

  /// `domain`: the piece's parameter box (u0, u1, v0, v1); `interior`: its shared edges.
  void consider(int piece, const Projection& p, const Eigen::Vector3d& x_s,
                const std::array<double, 4>& domain, const std::array<bool, 4>& interior) {
    if (p.status == Projection::Status::failed) {
      any_failed = true;
      return;
    }
    const double distance = (x_s - p.frame.point).norm();
    if (p.status == Projection::Status::converged) {
      if (distance < best_distance) {
        best_distance = distance;
        best = piece;
        projection = p;
      }
      return;
    }
    // outside this piece: the clamped point lies on an edge; is that edge shared?
    const double u = p.xi[0], v = p.xi[1];
    const std::array<bool, 4> on_edge{v <= domain[2], u >= domain[1], v >= domain[3],
                                      u <= domain[0]};
    bool shared = false;
    for (int e = 0; e < 4; ++e)
      shared = shared || (on_edge[e] && interior[e]);
    if (distance < edge_distance) { // the nearest point off every piece's interior
      edge_distance = distance;
      edge = shared ? piece : -1;
      edge_projection = p;
      const bool on_v = on_edge[0] || on_edge[2], on_u = on_edge[1] || on_edge[3];
      edge_direction = on_u && on_v ? -1 : (on_v ? 0 : 1);
    }
  }

  /// The status, and in `result.projection` the projection, of the nearest point; `piece` is
  /// the piece that carries it.
  MasterPoint::Status decide(const Eigen::Vector3d& x_s, MasterPoint& result, int& piece) const {
    const bool edge_nearest = edge_distance < best_distance - 1e-14 * (1 + edge_distance);
    if (edge_nearest && edge < 0)
      return MasterPoint::Status::outside;
    piece = best;
    result.projection = projection;
    if (edge_nearest) {
      // At a convex kink the gap is the distance to the edge point, along the line to it.
      piece = edge;
      result.kink = true;
      result.kink_direction = edge_direction;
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
    if (piece < 0)
      return any_failed ? MasterPoint::Status::failed : MasterPoint::Status::outside;
    return MasterPoint::Status::projected;
  }
};

std::array<double, 4> parameter_domain(const NurbsPatch& surface) {
  return {surface.knot_vector(0).first(), surface.knot_vector(0).last(),
          surface.knot_vector(1).first(), surface.knot_vector(1).last()};
}

} // namespace

void MasterConfiguration::add_basis(int index, MasterPoint& result) const {
  // An edge point of a convex kink starts no hysteresis: it is the nearest point of both pieces.
  result.piece = {result.kink ? -1 : index, result.projection.xi};
  if (master_.rigid())
    return;
  if (!master_.facets.empty()) {
    const MasterFacet& m = master_.facets[index];
    evaluate_local_basis(m.basis, result.projection.xi, result.values, result.derivatives);
    result.nodes = m.nodes;
    return;
  }
  const NurbsBasisValues basis = nurbs_basis(current_[index], result.projection.xi, 1);
  const MasterPatch& patch = master_.patches[index];
  for (const int a : basis.indices)
    result.nodes.push_back(patch.nodes[a]);
  result.values = basis.values;
  result.derivatives = basis.first;
}

MasterPoint MasterConfiguration::project_on_previous(const Eigen::Vector3d& x_s,
                                                     const MasterPiece& previous,
                                                     double reach) const {
  MasterPoint result; // far: not kept
  const bool lagrange = !master_.facets.empty();
  const int count = static_cast<int>(lagrange ? master_.facets.size() : current_.size());
  if (master_.plane || reach <= 0 || previous.index < 0 || previous.index >= count)
    return result;
  const int i = previous.index;
  const NurbsPatch& piece = lagrange ? bezier_[i] : current_[i];
  const std::array<bool, 4>& interior =
      lagrange ? master_.facets[i].interior : master_.patches[i].interior;
  // Continued across shared edges (v_min, u_max, v_max, u_min) by half its end element.
  auto end_element = [&](int d, bool last) {
    const std::vector<double> k = piece.knot_vector(d).unique_knots();
    return 0.5 * (last ? k[k.size() - 1] - k[k.size() - 2] : k[1] - k[0]);
  };
  ProjectionSettings settings;
  settings.extension = {
      interior[3] ? end_element(0, false) : 0.0, interior[1] ? end_element(0, true) : 0.0,
      interior[0] ? end_element(1, false) : 0.0, interior[2] ? end_element(1, true) : 0.0};
  Projection projection;
  try {
    projection = closest_point_projection(piece, x_s, previous.xi, settings);
  } catch (const Error&) {
    return result;
  }
  if (projection.status != Projection::Status::converged)
    return result;
  const std::array<double, 4> domain = parameter_domain(piece);
  const ParametricPoint inside{std::clamp(projection.xi[0], domain[0], domain[1]),
                               std::clamp(projection.xi[1], domain[2], domain[3]), 0};
  if (inside != projection.xi && (evaluate(piece, inside) - projection.frame.point).norm() > reach)
    return result;
  result.status = MasterPoint::Status::projected;
  result.projection = projection;
  add_basis(i, result);
  return result;
}

MasterPoint MasterConfiguration::project(const Eigen::Vector3d& x_s, const MasterPiece& previous,
                                         double reach) const {
  MasterPoint result;
  if (master_.plane) {
    result.status = MasterPoint::Status::projected;
    result.projection = closest_point_projection(*master_.plane, x_s);
    return result;
  }
  if (previous.index >= 0) {
    MasterPoint kept = project_on_previous(x_s, previous, reach);
    if (kept.status == MasterPoint::Status::projected)
      return kept;
  }
  if (!master_.facets.empty())
    return project_on_facets(x_s);
  NearestProjection nearest;
  bool any_candidate = false;
  for (std::size_t p = 0; p < current_.size(); ++p) {
    const std::vector<int> candidates = search_[p].candidates(x_s);
    if (candidates.empty())
      continue;
    any_candidate = true;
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
    // A piece whose nearest box is farther than the nearest point found cannot hold a nearer
    // one (the convex hull property).
    if (std::sqrt(by_distance.front().first) > nearest.nearest())
      continue;
    ParametricPoint guess{0, 0, 0};
    double nearest_sample = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < n_nearest; ++c) {
      const int f = by_distance[c].second;
      const std::array<double, 4>& box = facets_[p].parameter_boxes[f];
      for (const double s : {0.1, 0.5, 0.9})
        for (const double t : {0.1, 0.5, 0.9}) {
          const ParametricPoint xi{box[0] + s * (box[1] - box[0]), box[2] + t * (box[3] - box[2]),
                                   0};
          const double d = (evaluate(current_[p], xi) - x_s).squaredNorm();
          if (d < nearest_sample) {
            nearest_sample = d;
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
    nearest.consider(static_cast<int>(p), projection, x_s, parameter_domain(current_[p]),
                     master_.patches[p].interior);
  }
  if (!any_candidate)
    return result; // far
  int piece = -1;
  result.status = nearest.decide(x_s, result, piece);
  if (result.status == MasterPoint::Status::projected)
    add_basis(piece, result);
  return result;
}

MasterPoint MasterConfiguration::project_on_facets(const Eigen::Vector3d& x_s) const {
  MasterPoint result;
  const std::vector<int> candidates = facet_search_->candidates(x_s);
  if (candidates.empty())
    return result; // far
  // Nearest boxes first; a facet whose (not enlarged) box is farther than the best point found
  // cannot hold a nearer one (the convex hull property of its Bezier points).
  std::vector<std::pair<double, int>> by_distance;
  for (const int f : candidates) {
    const Eigen::Vector3d lo = facet_boxes_[f].lo.array() + margin_;
    const Eigen::Vector3d hi = facet_boxes_[f].hi.array() - margin_;
    by_distance.emplace_back((x_s - x_s.cwiseMax(lo).cwiseMin(hi)).norm(), f);
  }
  std::sort(by_distance.begin(), by_distance.end());
  NearestProjection nearest;
  for (const auto& [bound, f] : by_distance) {
    if (bound > nearest.nearest())
      break;
    Projection projection;
    try {
      projection = closest_point_projection(bezier_[f], x_s);
    } catch (const Error&) {
      projection.status = Projection::Status::failed;
    }
    nearest.consider(f, projection, x_s, {0.0, 1.0, 0.0, 1.0}, master_.facets[f].interior);
  }
  int best = -1;
  result.status = nearest.decide(x_s, result, best);
  if (result.status == MasterPoint::Status::projected)
    add_basis(best, result);
  return result;
}

} // namespace mortise
