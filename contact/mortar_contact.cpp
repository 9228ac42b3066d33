#include "contact/mortar_contact.hpp"

#include "geometry/error.hpp"

#include <algorithm>
#include <sstream>

namespace mortise {

Eigen::MatrixXd slave_points(const SlaveSurface& slave, int facet, const Eigen::VectorXd& x,
                             const DofMap& dofs) {
  const SlaveFacet& f = slave.facets[facet];
  Eigen::MatrixXd current(f.points.size(), 3);
  for (std::size_t a = 0; a < f.points.size(); ++a)
    for (int i = 0; i < 3; ++i)
      current(a, i) = x[dofs.dof(slave.body, slave.nodes[f.points[a]], i)];
  return f.points_x + f.values * current;
}

MortarContact::MortarContact(std::vector<ContactPair> pairs, const DofMap& dofs)
    : pairs_(std::move(pairs)), dofs_(dofs), states_(pairs_.size()) {
  for (ContactPair& pair : pairs_) {
    MORTISE_CHECK(pair.eps_N > 0, "contact pair \"" << pair.name << "\": eps_N must be positive");
    if (pair.search_margin <= 0)
      pair.search_margin = 2 * pair.slave.largest_facet;
    const bool al = pair.method == ContactMethod::augmented_lagrangian;
    multiplier_offset_.push_back(al ? n_unknowns_ : -1);
    if (al)
      n_unknowns_ += pair.slave.n_points();
  }
}

namespace {

/// Sums the entries of a sparse vector given as (index, value) pairs with repeated indices.
void merge(std::vector<std::pair<int, double>>& v) {
  std::sort(v.begin(), v.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t out = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (out > 0 && v[out - 1].first == v[k].first)
      v[out - 1].second += v[k].second;
    else
      v[out++] = v[k];
  }
  v.resize(out);
}

/// The kinematic vectors of one slave Gauss point (32), over the local dofs (slave then master).
struct PointVectors {
  std::vector<int> dofs;
  Eigen::VectorXd N, T1, T2, N1, N2;
};

PointVectors point_vectors(const SlaveSurface& slave, const SlaveFacet& facet, int g,
                           const MasterPoint& m, int master_body, const DofMap& dofs) {
  const int n_s = static_cast<int>(facet.points.size());
  const int n_m = static_cast<int>(m.nodes.size());
  PointVectors v;
  const int size = 3 * (n_s + n_m);
  v.dofs.reserve(size);
  for (const int a : facet.points)
    for (int i = 0; i < 3; ++i)
      v.dofs.push_back(dofs.dof(slave.body, slave.nodes[a], i));
  for (const int node : m.nodes)
    for (int i = 0; i < 3; ++i)
      v.dofs.push_back(dofs.dof(master_body, node, i));
  const SurfaceFrame& frame = m.projection.frame;
  v.N.setZero(size);
  v.T1.setZero(size);
  v.T2.setZero(size);
  v.N1.setZero(size);
  v.N2.setZero(size);
  for (int a = 0; a < n_s; ++a) {
    const double R = facet.values(g, a);
    v.N.segment<3>(3 * a) = R * frame.normal;
    v.T1.segment<3>(3 * a) = R * frame.tangents.col(0);
    v.T2.segment<3>(3 * a) = R * frame.tangents.col(1);
  }
  for (int b = 0; b < n_m; ++b) {
    const int k = 3 * (n_s + b);
    v.N.segment<3>(k) = -m.values[b] * frame.normal;
    v.T1.segment<3>(k) = -m.values[b] * frame.tangents.col(0);
    v.T2.segment<3>(k) = -m.values[b] * frame.tangents.col(1);
    v.N1.segment<3>(k) = -m.derivatives(b, 0) * frame.normal;
    v.N2.segment<3>(k) = -m.derivatives(b, 1) * frame.normal;
  }
  return v;
}

/// The geometric tangent of one Gauss point without the factor lambda_int w j: the
/// linearization of delta g_N, the paper's (70)-(71) with D_alpha, Nb_alpha of (33)-(35) and
/// A_ab = m_ab - g_N k_ab (11):
///   K = Nb_a D_a^T + D_a Nb_a^T + k_ab D_a D_b^T + g_N m^ab Nb_a Nb_b^T.
/// The signs are those of N_alpha = [0, -R^m_b,alpha n] of formulation.md (32); the restated
/// (70) carries the opposite sign on the Nb terms, which central differences of the residual
/// reject (tests/contact/test_mortar_contact.cpp). Derivation: with delta xi = D . delta u (the
/// variation of (3)) and Delta n = -m^ab (n . Delta tau_a) tau_b,
///   Delta delta g_N = -(delta x_m,a . n) Delta xi^a + (delta x_s - delta x_m) . Delta n.
Eigen::MatrixXd geometric_tangent(const PointVectors& v, const SurfaceFrame& frame, double g) {
  const Eigen::Matrix2d& k = frame.curvature;
  const Eigen::Matrix2d& mi = frame.inverse_metric;
  const Eigen::Matrix2d A = frame.metric - g * k;
  const double det = A.determinant();
  const Eigen::VectorXd P1 = v.T1 - g * v.N1, P2 = v.T2 - g * v.N2;
  const Eigen::VectorXd D1 = (A(1, 1) * P1 - A(0, 1) * P2) / det;
  const Eigen::VectorXd D2 = (A(0, 0) * P2 - A(0, 1) * P1) / det;
  const Eigen::VectorXd Nb1 = v.N1 - k(0, 0) * D1 - k(0, 1) * D2;
  const Eigen::VectorXd Nb2 = v.N2 - k(0, 1) * D1 - k(1, 1) * D2;
  Eigen::MatrixXd K = g * (mi(0, 0) * Nb1 * Nb1.transpose() +
                           mi(0, 1) * (Nb1 * Nb2.transpose() + Nb2 * Nb1.transpose()) +
                           mi(1, 1) * Nb2 * Nb2.transpose());
  K += D1 * Nb1.transpose() + D2 * Nb2.transpose() + Nb1 * D1.transpose() + Nb2 * D2.transpose();
  K += k(0, 0) * D1 * D1.transpose() + k(1, 1) * D2 * D2.transpose() +
       k(0, 1) * (D1 * D2.transpose() + D2 * D1.transpose());
  return K;
}

} // namespace

void MortarContact::add(const Eigen::VectorXd& x, int first, const Evaluation& at,
                        Eigen::VectorXd& R, std::vector<Eigen::Triplet<double>>* K) {
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const ContactPair& pair = pairs_[k];
    const SlaveSurface& slave = pair.slave;
    ContactState& state = states_[k];
    const bool al = pair.method == ContactMethod::augmented_lagrangian;
    const int n = slave.n_points();
    const int n_facets = static_cast<int>(slave.facets.size());
    const int n_g = slave.n_gauss * slave.n_gauss;

    // Search and projection of every slave Gauss point in the current configuration (3).
    const MasterConfiguration master(pair.master, x, dofs_, pair.search_margin);
    std::vector<std::vector<MasterPoint>> projected(n_facets);
#pragma omp parallel for schedule(dynamic)
    for (int f = 0; f < n_facets; ++f) {
      const Eigen::MatrixXd xs = slave_points(slave, f, x, dofs_);
      projected[f].resize(n_g);
      for (int g = 0; g < n_g; ++g)
        projected[f][g] = master.project(xs.row(g).transpose());
    }

    // Weighted gaps (42) over the projected Gauss points.
    state = ContactState{};
    state.weighted_gap.setZero(n);
    state.projected_area.setZero(n);
    state.multiplier.setZero(n);
    state.lambda_eff.setZero(n);
    state.active.assign(n, 0);
    Eigen::VectorXd gap_integral = Eigen::VectorXd::Zero(n);
    std::vector<char> far(n, 0);
    for (int f = 0; f < n_facets; ++f) {
      const SlaveFacet& facet = slave.facets[f];
      for (int g = 0; g < n_g; ++g) {
        const MasterPoint& m = projected[f][g];
        switch (m.status) {
        case MasterPoint::Status::projected:
          ++state.n_projected;
          break;
        case MasterPoint::Status::outside:
          ++state.n_outside;
          continue;
        case MasterPoint::Status::failed:
          ++state.n_failed;
          continue;
        case MasterPoint::Status::far:
          ++state.n_far;
          for (const int a : facet.points)
            far[a] = 1;
          continue;
        }
        for (std::size_t a = 0; a < facet.points.size(); ++a) {
          const double Rw = facet.values(g, a) * facet.weights[g];
          state.projected_area[facet.points[a]] += Rw;
          gap_integral[facet.points[a]] += Rw * m.projection.gap;
        }
      }
    }

    // Active set (41): lambda_hat_A = lambda_A + eps_N g_NA <= 0.
    const int offset = al ? first + multiplier_offset_[k] : -1;
    Eigen::VectorXd lambda_hat = Eigen::VectorXd::Zero(n);
    for (int a = 0; a < n; ++a) {
      if (al)
        state.multiplier[a] = x[offset + a];
      if (far[a] || state.projected_area[a] <= 0)
        continue;
      state.weighted_gap[a] = gap_integral[a] / state.projected_area[a];
      lambda_hat[a] = state.multiplier[a] + pair.eps_N * state.weighted_gap[a];
      state.active[a] = al ? lambda_hat[a] <= 0 : lambda_hat[a] < 0;
    }
    if (at.iteration == 0 && pair.initial_gap >= 0 &&
        std::none_of(state.active.begin(), state.active.end(), [](char c) { return c; }))
      for (int a = 0; a < n; ++a)
        if (!far[a] && state.projected_area[a] > 0 && state.weighted_gap[a] <= pair.initial_gap)
          state.active[a] = 1;
    for (int a = 0; a < n; ++a)
      if (state.active[a]) {
        state.lambda_eff[a] = lambda_hat[a];
        ++state.n_active;
      }

    // Multiplier equations (48): g_NA A'_A on the active set, -lambda_A A_A / eps_N elsewhere.
    if (al)
      for (int a = 0; a < n; ++a) {
        if (state.active[a]) {
          R[offset + a] += gap_integral[a];
        } else {
          R[offset + a] += -state.multiplier[a] * slave.areas[a] / pair.eps_N;
          if (K)
            K->emplace_back(offset + a, offset + a, -slave.areas[a] / pair.eps_N);
        }
      }

    // Displacement residual (50)-(51) and the geometric tangent (70)-(71), Gauss point by Gauss
    // point; int R_A N dGamma per active control point for the main tangent (61)-(66).
    std::vector<std::vector<std::pair<int, double>>> RN(n);
    const bool curved = !pair.master.plane.has_value() && pair.geometric_tangent;
    for (int f = 0; f < n_facets; ++f) {
      const SlaveFacet& facet = slave.facets[f];
      const int n_s = static_cast<int>(facet.points.size());
      for (int g = 0; g < n_g; ++g) {
        const MasterPoint& m = projected[f][g];
        if (m.status != MasterPoint::Status::projected)
          continue;
        bool any_active = false;
        double lambda_int = 0.0; // (45), (52)
        for (int a = 0; a < n_s; ++a)
          if (state.active[facet.points[a]]) {
            any_active = true;
            lambda_int += lambda_hat[facet.points[a]] * facet.values(g, a);
          }
        if (!any_active)
          continue;
        const PointVectors v = point_vectors(slave, facet, g, m, pair.master.body, dofs_);
        const double w = facet.weights[g];
        for (std::size_t i = 0; i < v.dofs.size(); ++i)
          R[v.dofs[i]] += lambda_int * w * v.N[i];
        state.force -= lambda_int * w * m.projection.frame.normal;
        for (int a = 0; a < n_s; ++a)
          if (state.active[facet.points[a]])
            for (std::size_t i = 0; i < v.dofs.size(); ++i)
              RN[facet.points[a]].emplace_back(v.dofs[i], facet.values(g, a) * w * v.N[i]);
        if (K && curved && lambda_int != 0.0) {
          const Eigen::MatrixXd Kg =
              lambda_int * w * geometric_tangent(v, m.projection.frame, m.projection.gap);
          for (std::size_t j = 0; j < v.dofs.size(); ++j)
            for (std::size_t i = 0; i < v.dofs.size(); ++i)
              K->emplace_back(v.dofs[i], v.dofs[j], Kg(i, j));
        }
      }
    }
    if (!K)
      continue;
    // Main tangent: K_uu = sum_A eps_N / A'_A (int R_A N)(int R_A N)^T (62), K_ul = int N R_A on
    // the active set (63)-(64) and its transpose.
    for (int a = 0; a < n; ++a) {
      if (!state.active[a])
        continue;
      merge(RN[a]);
      const double factor = pair.eps_N / state.projected_area[a];
      for (const auto& [j, gj] : RN[a])
        for (const auto& [i, gi] : RN[a])
          K->emplace_back(i, j, factor * gi * gj);
      if (al)
        for (const auto& [i, gi] : RN[a]) {
          K->emplace_back(i, offset + a, gi);
          K->emplace_back(offset + a, i, gi);
        }
    }
  }
}

std::string MortarContact::status() const {
  std::ostringstream out;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const ContactState& s = states_[k];
    out << (k ? ", " : "") << pairs_[k].name << ": " << s.n_active << " active";
    if (s.n_failed)
      out << ", " << s.n_failed << " projections failed";
  }
  return out.str();
}

} // namespace mortise
