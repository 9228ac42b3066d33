#include "contact/mortar_contact.hpp"

#include "contact/contact_kinematics.hpp"

#include "analysis/phase_times.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

namespace mortise {

/// At a convex kink of a C0 master the tangent's 1/g is taken at |g| >= this fraction of the
/// largest slave facet (contact_kinematics.hpp: the distance to an edge is not smooth at 0).
constexpr double kink_smallest_gap = 1e-3;

Eigen::MatrixXd slave_points(const SlaveSurface& slave, int facet, const Eigen::VectorXd& x,
                             const DofMap& dofs) {
  const SlaveFacet& f = slave.facets[facet];
  Eigen::MatrixXd current(f.points.size(), 3);
  for (std::size_t a = 0; a < f.points.size(); ++a)
    for (int i = 0; i < 3; ++i)
      current(a, i) = x[dofs.dof(slave.body, slave.nodes[f.points[a]], i)];
  return f.points_x + f.values * current;
}

double contact_stiffness(const ContactPair& pair) {
  MORTISE_CHECK(pair.slave.largest_facet > 0,
                "contact pair \"" << pair.name << "\": the slave surface has no extent");
  return pair.modulus / pair.slave.largest_facet;
}

Eigen::VectorXd MortarContact::residual_weights() const {
  Eigen::VectorXd weights(n_unknowns_);
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (multiplier_offset_[k] >= 0)
      weights.segment(multiplier_offset_[k], pairs_[k].slave.n_points())
          .setConstant(std::max(pairs_[k].eps_N, contact_stiffness(pairs_[k])));
  return weights;
}

namespace {

/// Every piece of the master is bilinear (N1, L1): a piece continued beyond its edge is its own
/// plane, which leaves the neighbouring piece at most reach x sin(kink angle) away; a curved piece
/// continued as a polynomial departs from the surface faster.
bool flat_pieces(const MasterSurface& master) {
  for (const MasterPatch& piece : master.patches)
    if (piece.reference.degree(0) > 1 || piece.reference.degree(1) > 1)
      return false;
  for (const MasterFacet& facet : master.facets)
    if (facet.basis.degree[0] > 1 || facet.basis.degree[1] > 1)
      return false;
  return true;
}

} // namespace

MortarContact::MortarContact(std::vector<ContactPair> pairs, const DofMap& dofs)
    : pairs_(std::move(pairs)), dofs_(dofs), states_(pairs_.size()), committed_(pairs_.size()),
      accepted_(pairs_.size()), trial_(pairs_.size()), masters_(pairs_.size()) {
  for (ContactPair& pair : pairs_) {
    MORTISE_CHECK(pair.modulus > 0 && pair.eps_N >= 0 && pair.eps_N_relative > 0,
                  "contact pair \"" << pair.name
                                    << "\": the modulus and eps_N_relative must be positive, "
                                       "eps_N positive or 0 (relative)");
    if (pair.eps_N == 0)
      pair.eps_N = pair.eps_N_relative * contact_stiffness(pair);
    if (pair.search_margin <= 0)
      pair.search_margin = 2 * pair.slave.largest_facet;
    if (pair.kink_hysteresis < 0)
      pair.kink_hysteresis = (flat_pieces(pair.master) ? 0.15 : 0.1) * pair.slave.largest_facet;
    const bool al = pair.method == ContactMethod::augmented_lagrangian;
    multiplier_offset_.push_back(al ? n_unknowns_ : -1);
    if (al)
      n_unknowns_ += pair.slave.n_points();
    // the support of control point A: the facets holding it; their dofs, A's row of (62)-(64)
    const SlaveSurface& slave = pair.slave;
    std::vector<std::vector<int>> support_dofs(slave.n_points());
    for (const SlaveFacet& facet : slave.facets)
      for (const int a : facet.points)
        for (const int b : facet.points)
          for (int i = 0; i < 3; ++i)
            support_dofs[a].push_back(dofs_.dof(slave.body, slave.nodes[b], i));
    SlaveCoupling coupling;
    for (int a = 0; a < slave.n_points(); ++a) {
      std::vector<int>& d = support_dofs[a];
      std::sort(d.begin(), d.end());
      d.erase(std::unique(d.begin(), d.end()), d.end());
      for (const int j : d) {
        for (const int i : d)
          coupling.dof_pairs.emplace_back(i, j);
        if (al)
          coupling.multiplier.emplace_back(j, a);
      }
    }
    std::sort(coupling.dof_pairs.begin(), coupling.dof_pairs.end());
    coupling.dof_pairs.erase(std::unique(coupling.dof_pairs.begin(), coupling.dof_pairs.end()),
                             coupling.dof_pairs.end());
    slave_coupling_.push_back(std::move(coupling));
  }
}

namespace {

/// Sums the entries of a sparse vector given as (index, value) pairs with repeated indices.
void merge(std::vector<std::pair<int, double>>& v) {
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t out = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (out > 0 && v[out - 1].first == v[k].first)
      v[out - 1].second += v[k].second;
    else
      v[out++] = v[k];
  }
  v.resize(out);
}

/// Search and projection of every slave Gauss point in the current configuration (3) of the
/// master: per facet, per Gauss point. `previous`: the pieces that carried them at the
/// evaluation this one continues; `pieces`: those that carry them now.
std::vector<std::vector<MasterPoint>>
project_slave_points(const ContactPair& pair, const MasterConfiguration& master,
                     const Eigen::VectorXd& x, const DofMap& dofs,
                     const std::vector<std::vector<MasterPiece>>& previous,
                     std::vector<std::vector<MasterPiece>>& pieces) {
  const SlaveSurface& slave = pair.slave;
  const int n_facets = static_cast<int>(slave.facets.size());
  std::vector<std::vector<MasterPoint>> projected(n_facets);
  pieces.assign(n_facets, {});
  // A slave surface whose box meets no enlarged master facet box is far everywhere: no projection.
  AxisAlignedBox slave_box;
  for (int f = 0; f < n_facets; ++f) {
    const Eigen::MatrixXd xs = slave_points(slave, f, x, dofs);
    for (int g = 0; g < xs.rows(); ++g)
      slave_box.extend(Eigen::Vector3d(xs.row(g).transpose()));
  }
  if (!master.meets(slave_box)) {
    for (int f = 0; f < n_facets; ++f)
      projected[f].resize(slave.facets[f].values.rows()); // MasterPoint::Status::far
    return projected;
  }
  const PhaseTimer projection(Phase::projection);
#pragma omp parallel for schedule(dynamic)
  for (int f = 0; f < n_facets; ++f) {
    const Eigen::MatrixXd xs = slave_points(slave, f, x, dofs);
    projected[f].resize(xs.rows());
    pieces[f].resize(xs.rows());
    const bool known =
        f < static_cast<int>(previous.size()) && static_cast<int>(previous[f].size()) == xs.rows();
    for (int g = 0; g < xs.rows(); ++g) {
      projected[f][g] = master.project(
          xs.row(g).transpose(), known ? previous[f][g] : MasterPiece{}, pair.kink_hysteresis);
      pieces[f][g] = projected[f][g].piece;
    }
  }
  return projected;
}

/// Per slave control point: int Phi_A g_N over the projected Gauss points (the numerator of (42))
/// and the smallest g_N in its support. Also fills the state's projected areas A'_A and
/// projection counts.
struct WeightedGaps {
  Eigen::VectorXd integral;
  Eigen::VectorXd nearest;
};

WeightedGaps weighted_gaps(const SlaveSurface& slave,
                           const std::vector<std::vector<MasterPoint>>& projected,
                           ContactState& state) {
  const int n = slave.n_points();
  state = ContactState{};
  state.weighted_gap.setZero(n);
  state.projected_area.setZero(n);
  state.multiplier.setZero(n);
  state.lambda_eff.setZero(n);
  state.active.assign(n, 0);
  WeightedGaps gaps{Eigen::VectorXd::Zero(n),
                    Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity())};
  for (std::size_t f = 0; f < slave.facets.size(); ++f) {
    const SlaveFacet& facet = slave.facets[f];
    for (std::size_t g = 0; g < projected[f].size(); ++g) {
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
        continue;
      }
      for (std::size_t a = 0; a < facet.points.size(); ++a) {
        const int A = facet.points[a];
        const double Rw = facet.multipliers(g, a) * facet.weights[g];
        state.projected_area[A] += Rw;
        gaps.integral[A] += Rw * m.projection.gap;
        if (facet.multipliers(g, a) != 0.0)
          gaps.nearest[A] = std::min(gaps.nearest[A], m.projection.gap);
      }
    }
  }
  return gaps;
}

/// A dense block of the tangent over the dofs it has met: the geometric tangents of one slave
/// facet's Gauss points (its slave dofs and those of the master pieces they project on), summed
/// here and emitted as triplets once per facet rather than once per Gauss point.
struct LocalTangent {
  std::vector<int> dofs;
  Eigen::MatrixXd K;
  void add(const std::vector<int>& d, const Eigen::MatrixXd& k) {
    std::vector<int> at(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) {
      const auto found = std::find(dofs.begin(), dofs.end(), d[i]);
      at[i] = static_cast<int>(found - dofs.begin());
      if (found == dofs.end())
        dofs.push_back(d[i]);
    }
    const int n = static_cast<int>(dofs.size());
    if (n > K.rows()) { // grow, keeping the sums so far
      Eigen::MatrixXd bigger = Eigen::MatrixXd::Zero(2 * n, 2 * n);
      bigger.topLeftCorner(K.rows(), K.cols()) = K;
      K.swap(bigger);
    }
    for (std::size_t j = 0; j < d.size(); ++j)
      for (std::size_t i = 0; i < d.size(); ++i)
        K(at[i], at[j]) += k(i, j);
  }
  /// Appends the block to `out` and starts again empty.
  void emit(std::vector<Eigen::Triplet<double>>& out) {
    const int n = static_cast<int>(dofs.size());
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        out.emplace_back(dofs[i], dofs[j], K(i, j));
    K.topLeftCorner(n, n).setZero();
    dofs.clear();
  }
};

/// Multiplier equations (48): g_NA A'_A on the active set, -lambda_A A_A / eps_N elsewhere (the
/// mean area where A_A <= 0).
void add_multiplier_equations(const ContactPair& pair, const ContactState& state,
                              const Eigen::VectorXd& gap_integral, int offset, Eigen::VectorXd& R,
                              std::vector<Eigen::Triplet<double>>* K) {
  const SlaveSurface& slave = pair.slave;
  const double mean_area = slave.areas.cwiseAbs().mean();
  for (int a = 0; a < slave.n_points(); ++a) {
    if (state.active[a]) {
      R[offset + a] += gap_integral[a];
    } else {
      const double area = slave.areas[a] > 0 ? slave.areas[a] : mean_area;
      R[offset + a] += -state.multiplier[a] * area / pair.eps_N;
      if (K)
        K->emplace_back(offset + a, offset + a, -area / pair.eps_N);
    }
  }
}

/// The displacement residual (50)-(51) and the geometric tangent (70)-(71), Gauss point by Gauss
/// point, and the contact force on the slave; returns int R_A N dGamma per active control point
/// (sparse, repeated indices) for the main tangent (61)-(66).
std::vector<std::vector<std::pair<int, double>>>
add_gauss_point_terms(const ContactPair& pair, ContactState& state,
                      const Eigen::VectorXd& lambda_hat,
                      const std::vector<std::vector<MasterPoint>>& projected, const DofMap& dofs,
                      Eigen::VectorXd& R, std::vector<Eigen::Triplet<double>>* K) {
  const SlaveSurface& slave = pair.slave;
  std::vector<std::vector<std::pair<int, double>>> RN(slave.n_points());
  const bool curved = !pair.master.plane.has_value() && pair.geometric_tangent;
  LocalTangent geometric;
  for (std::size_t f = 0; f < slave.facets.size(); ++f) {
    const SlaveFacet& facet = slave.facets[f];
    const int n_s = static_cast<int>(facet.points.size());
    for (std::size_t g = 0; g < projected[f].size(); ++g) {
      const MasterPoint& m = projected[f][g];
      if (m.status != MasterPoint::Status::projected)
        continue;
      bool any_active = false;
      double lambda_int = 0.0; // (45), (52)
      for (int a = 0; a < n_s; ++a)
        if (state.active[facet.points[a]]) {
          any_active = true;
          lambda_int += lambda_hat[facet.points[a]] * facet.multipliers(g, a);
        }
      if (!any_active)
        continue;
      std::vector<int> slave_dofs;
      for (const int a : facet.points)
        for (int i = 0; i < 3; ++i)
          slave_dofs.push_back(dofs.dof(slave.body, slave.nodes[a], i));
      const ContactKinematics v = contact_kinematics(facet.values.row(g).transpose(), slave_dofs, m,
                                                     pair.master.body, dofs);
      const double w = facet.weights[g];
      for (std::size_t i = 0; i < v.dofs.size(); ++i)
        R[v.dofs[i]] += lambda_int * w * v.N[i];
      state.force -= lambda_int * w * m.projection.frame.normal;
      for (int a = 0; a < n_s; ++a)
        if (state.active[facet.points[a]])
          for (std::size_t i = 0; i < v.dofs.size(); ++i)
            RN[facet.points[a]].emplace_back(v.dofs[i], facet.multipliers(g, a) * w * v.N[i]);
      if (K && (curved || m.kink) && pair.geometric_tangent && lambda_int != 0.0) {
        const Eigen::MatrixXd Kg =
            lambda_int * w *
            (m.kink ? kink_second_variation(facet.values.row(g).transpose(), m,
                                            kink_smallest_gap * slave.largest_facet)
                    : gap_second_variation(v, m.projection.frame, m.projection.gap));
        geometric.add(v.dofs, Kg);
      }
    }
    if (K)
      geometric.emit(*K);
  }
  return RN;
}

/// Main tangent: K_uu = sum_A eps_N / A'_A (int R_A N)(int R_A N)^T (62), K_ul = int N R_A on
/// the active set (63)-(64) and its transpose (offset < 0: penalty, no multipliers).
void add_main_tangent(const ContactPair& pair, const ContactState& state, int offset,
                      std::vector<std::vector<std::pair<int, double>>>& RN,
                      std::vector<Eigen::Triplet<double>>& K) {
  for (int a = 0; a < pair.slave.n_points(); ++a) {
    if (!state.active[a])
      continue;
    merge(RN[a]);
    const double factor = pair.eps_N / state.projected_area[a];
    for (const auto& [j, gj] : RN[a])
      for (const auto& [i, gi] : RN[a])
        K.emplace_back(i, j, factor * gi * gj);
    if (offset >= 0)
      for (const auto& [i, gi] : RN[a]) {
        K.emplace_back(i, offset + a, gi);
        K.emplace_back(offset + a, i, gi);
      }
  }
}

} // namespace

void MortarContact::begin_increment() {
  accepted_ = committed_;
  first_trial_ = true;
}

void MortarContact::accept() {
  accepted_ = trial_;
  first_trial_ = false;
}

void MortarContact::commit() {
  committed_ = accepted_;
}

void MortarContact::roll_back() {
  // The master pieces where the failed solve's last trial saw each slave point are kept as the
  // retry's start (they only guide the projection and its hysteresis): a cut-back retry that
  // starts from the committed pieces took 1864 linear solves instead of 204 on the ring with L2,
  // and more cutbacks and relaxations on both L2 ironing samples.
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    committed_[k].pieces = trial_[k].pieces;
  accepted_ = committed_;
  first_trial_ = true;
}

void MortarContact::restore_history(const std::any& history) {
  committed_ = std::any_cast<const std::vector<History>&>(history);
  accepted_ = committed_;
  first_trial_ = true;
}

void MortarContact::evaluate(const Eigen::VectorXd& x, int first, double, Eigen::VectorXd& R,
                             std::vector<Eigen::Triplet<double>>* K) {
  const PhaseTimer timer(Phase::contact_assembly);
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    evaluate_pair(static_cast<int>(k), x, first, R, K);
}

const MasterConfiguration& MortarContact::master_at(int k, const Eigen::VectorXd& x) {
  // The master's boxes, extraction and search tree, built once; a body's moved to x (its boxes
  // and tree refitted) at every evaluation.
  const ContactPair& pair = pairs_[k];
  std::unique_ptr<MasterConfiguration>& master = masters_[k];
  const PhaseTimer search(Phase::contact_search);
  if (!master) {
    master = std::make_unique<MasterConfiguration>(pair.master, x, dofs_, pair.search_margin);
    ++n_master_builds_;
  } else if (!pair.master.rigid()) {
    master->update(x, dofs_);
    ++n_master_refits_;
  }
  return *master;
}

void MortarContact::evaluate_pair(int k, const Eigen::VectorXd& x, int first, Eigen::VectorXd& R,
                                  std::vector<Eigen::Triplet<double>>* K) {
  const ContactPair& pair = pairs_[k];
  const SlaveSurface& slave = pair.slave;
  ContactState& state = states_[k];
  const bool al = pair.method == ContactMethod::augmented_lagrangian;
  const int n = slave.n_points();
  const MasterConfiguration& master = master_at(k, x);
  const History& before = accepted_[k];
  History& now = trial_[k];
  const std::vector<std::vector<MasterPoint>> projected =
      project_slave_points(pair, master, x, dofs_, before.pieces, now.pieces);
  const WeightedGaps gaps = weighted_gaps(slave, projected, state);

  // Active set (41): lambda_hat_A = lambda_A + eps_N g_NA <= 0, by the pair's rules (from the
  // committed state at the solve's first trial).
  const int offset = al ? first + multiplier_offset_[k] : -1;
  ActiveSetTrial trial{Eigen::VectorXd::Zero(n), state.projected_area, Eigen::VectorXd::Zero(n),
                       gaps.nearest, !al};
  for (int a = 0; a < n; ++a) {
    if (al)
      state.multiplier[a] = x[offset + a];
    if (state.projected_area[a] <= 0)
      continue;
    state.weighted_gap[a] = gaps.integral[a] / state.projected_area[a];
    trial.lambda_hat[a] = state.multiplier[a] + pair.eps_N * state.weighted_gap[a];
  }
  trial.weighted_gap = state.weighted_gap;
  now.active_set = choose_active_set(pair.active_set, trial, before.active_set, first_trial_);
  state.active = now.active_set.active;
  for (int a = 0; a < n; ++a)
    if (state.active[a]) {
      state.lambda_eff[a] = trial.lambda_hat[a];
      ++state.n_active;
    }
  if (al)
    add_multiplier_equations(pair, state, gaps.integral, offset, R, K);
  std::vector<std::vector<std::pair<int, double>>> RN =
      add_gauss_point_terms(pair, state, trial.lambda_hat, projected, dofs_, R, K);
  if (!K)
    return;
  for (const auto& [i, j] : slave_coupling_[k].dof_pairs)
    K->emplace_back(i, j, 0.0);
  for (const auto& [i, a] : slave_coupling_[k].multiplier) {
    K->emplace_back(i, offset + a, 0.0);
    K->emplace_back(offset + a, i, 0.0);
  }
  add_main_tangent(pair, state, offset, RN, *K);
}

bool MortarContact::release_held() {
  bool any = false;
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    any = mortise::release_held(trial_[k].active_set, accepted_[k].active_set) || any;
  return any;
}

DiscreteState MortarContact::discrete_state() const {
  DiscreteState state;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const ContactState& s = states_[k];
    state.flags.insert(state.flags.end(), s.active.begin(), s.active.end());
    // Every Gauss point's piece, whether its facet carries force or not: a mask by the active
    // set would turn every switch of a flag into a change of branches.
    for (const std::vector<MasterPiece>& facet : trial_[k].pieces)
      for (const MasterPiece& piece : facet)
        state.branches.push_back(piece.index);
  }
  return state;
}

std::string MortarContact::status() const {
  std::ostringstream out;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const ContactState& s = states_[k];
    out << (k ? ", " : "") << pairs_[k].name << ": " << s.n_active << " active";
    if (s.n_failed)
      out << ", " << s.n_failed << " projections failed";
    const std::vector<char>& held = trial_[k].active_set.held;
    if (const auto n_held = std::count(held.begin(), held.end(), 1))
      out << ", " << n_held << " held";
  }
  return out.str();
}

} // namespace mortise
