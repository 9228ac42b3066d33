#include "analysis/assembly.hpp"
#include "contact/contact_kinematics.hpp"
#include "contact/mortar_contact.hpp"
#include "geometry/constructors.hpp"
#include "geometry/lagrange_mesh.hpp"
#include "geometry/refinement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <iostream>
#include <limits>
#include <random>
#include <set>

using namespace mortise;

namespace {

enum class MasterKind { nurbs, rigid_nurbs, lagrange };

/// A slave block (its top face, degree 2, 3 x 3 facets) pressed against the outer surface of a
/// cylindrical shell (axis y, radius 1, degree 2 along the arc, C0 at its bottom line): near
/// x = 0 the block's face is inside the cylinder, near x = +-0.3 it is open. The cylinder is a
/// NURBS body, a rigid NURBS surface, or a Lagrange body of order 2 converted from it.
struct CylinderScene {
  std::vector<Body> bodies;
  MultiPatch cylinder;
  std::vector<std::vector<int>> cylinder_nodes;
  MasterKind kind;
  explicit CylinderScene(MasterKind master = MasterKind::nurbs, double width = 1.0) : kind(master) {
    MultiPatch block = box({-0.3, -0.3, -1.3}, {0.6, 0.6, 0.31});
    for (int d = 0; d < 2; ++d)
      block.patches[0] =
          refine(block.patches[0], d, 1, uniform_split_knots(block.patches[0].knot_vector(d), 3));
    cylinder = cylindrical_shell_sector({0, 0, 0}, 0.8, {0.2}, 1.6, width);
    cylinder.patches[0] = refine_uniformly(refine_uniformly(cylinder.patches[0], 0, 8), 2, 4);
    int n_global = 0;
    cylinder_nodes = global_control_points(cylinder, n_global);
    const Material material = LinearElastic{LameParameters::from_young_poisson(1.0, 0.3)};
    bodies.push_back({"block", discretize(block, QuadratureChoice::p_plus_1), material});
    if (kind == MasterKind::lagrange)
      bodies.push_back({"cylinder",
                        discretize(to_lagrange(cylinder, {2, NodePlacement::equispaced, false, ""}),
                                   QuadratureChoice::p_plus_1),
                        material});
    else
      bodies.push_back({"cylinder", discretize(cylinder, QuadratureChoice::p_plus_1), material});
  }
  ContactPair pair(ContactMethod method) const {
    ContactPair p;
    p.name = "block-cylinder";
    p.slave = slave_surface(bodies[0].mesh, 0, "zmax", 6);
    p.master.name = "outer";
    p.master.body = kind == MasterKind::rigid_nurbs ? -1 : 1;
    if (kind == MasterKind::lagrange) {
      p.master.facets = lagrange_master_facets(bodies[1].mesh, "outer");
      p.master.reference_nodes = bodies[1].mesh.reference_nodes;
    } else {
      p.master.patches = master_patches(
          cylinder, kind == MasterKind::nurbs ? cylinder_nodes : std::vector<std::vector<int>>{},
          "outer");
    }
    p.method = method;
    p.eps_N = 10;
    return p;
  }
};

/// Central differences of the contact residual in the given unknowns against its tangent:
/// returns |K - K_fd|_F / |K|_F over those columns.
double tangent_error(MortarContact& contact, const Eigen::VectorXd& x, int first,
                     const std::vector<int>& columns) {
  const int n = static_cast<int>(x.size());
  Eigen::VectorXd R = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Triplet<double>> entries;
  contact.evaluate(x, first, 1.0, R, &entries);
  SparseMatrix K(n, n);
  K.setFromTriplets(entries.begin(), entries.end());
  const Eigen::MatrixXd dense = K;
  const double h = 1e-6;
  double error = 0.0, norm = 0.0;
  for (const int j : columns) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    Eigen::VectorXd Rp = Eigen::VectorXd::Zero(n), Rm = Eigen::VectorXd::Zero(n);
    contact.evaluate(xp, first, 1.0, Rp, nullptr);
    contact.evaluate(xm, first, 1.0, Rm, nullptr);
    const Eigen::VectorXd fd = (Rp - Rm) / (2 * h);
    error += (fd - dense.col(j)).squaredNorm();
    norm += dense.col(j).squaredNorm();
  }
  return std::sqrt(error / norm);
}

/// A trilinear slab [-1, 1] x [-0.5, 0.5] x [-1, 0], 2 x 2 elements on top, whose top has a
/// valley along y at x = 0: z = -0.5 + 0.5 |x| (its middle control points lowered by 0.5).
MultiPatch valley_slab() {
  MultiPatch slab = box({-1, -0.5, -1}, {2, 1, 1});
  slab.patches[0] = refine_uniformly(refine_uniformly(slab.patches[0], 0, 2), 1, 2);
  const NurbsPatch& s = slab.patches[0];
  ControlNet points = s.control_points();
  for (int j = 0; j < s.n_basis(1); ++j)
    points(s.index(1, j, 1), 2) -= 0.5;
  slab.patches[0] = NurbsPatch(s.knot_vectors(), points, s.weights());
  return slab;
}

/// A block 0.6 x 0.6 x 0.3 (3 x 3 facets below) whose bottom face lies at z = -0.55, 0.05 below
/// the valley line of valley_slab(), and the pair of its bottom (slave) on the slab's top.
struct BlockOnValley {
  MultiPatch slab = valley_slab();
  std::vector<Body> bodies;
  BlockOnValley() {
    MultiPatch block = box({-0.3, -0.3, -0.55}, {0.6, 0.6, 0.3});
    for (int d = 0; d < 2; ++d)
      block.patches[0] = refine_uniformly(block.patches[0], d, 3);
    const Material material = LinearElastic{LameParameters::from_young_poisson(1.0, 0.3)};
    bodies.push_back({"block", discretize(block, QuadratureChoice::p_plus_1), material});
    bodies.push_back({"slab", discretize(slab, QuadratureChoice::p_plus_1), material});
  }
  ContactPair pair() const {
    int n_global = 0;
    ContactPair p;
    p.name = "block-slab";
    p.slave = slave_surface(bodies[0].mesh, 0, "zmin", 6);
    p.master.name = "zmax";
    p.master.body = 1;
    p.master.patches = master_patches(slab, global_control_points(slab, n_global), "zmax");
    return p;
  }
};

struct TangentCase {
  CylinderScene scene;
  DofMap dofs = dof_map(scene.bodies);
  std::unique_ptr<MortarContact> contact;
  Eigen::VectorXd x;
  std::vector<int> columns;
  TangentCase(ContactMethod method, bool geometric, MasterKind master = MasterKind::nurbs)
      : scene(master) {
    ContactPair pair = scene.pair(method);
    pair.geometric_tangent = geometric;
    std::vector<ContactPair> pairs;
    pairs.push_back(std::move(pair));
    contact = std::make_unique<MortarContact>(std::move(pairs), dofs);
    const int n = dofs.n_dofs + contact->n_unknowns();
    x.setZero(n);
    // small smooth displacements of both surfaces, so that the master is not a cylinder any more
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int d = 0; d < dofs.n_dofs; ++d)
      x[d] = 0.002 * unit(rng);
    Eigen::VectorXd R = Eigen::VectorXd::Zero(n);
    contact->evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
    const ContactState& s = contact->states()[0];
    const ContactPair& p = contact->pairs()[0];
    if (method == ContactMethod::augmented_lagrangian)
      // multipliers that make two thirds of the control points clearly active, the rest not
      for (int a = 0; a < p.slave.n_points(); ++a)
        x[dofs.n_dofs + a] = -p.eps_N * s.weighted_gap[a] + (a % 3 ? -0.05 : 0.05);
    for (const int node : p.slave.nodes)
      for (int i = 0; i < 3; ++i)
        columns.push_back(dofs.dof(0, node, i));
    // the master nodes the residual depends on: those of the master elements that carry the
    // projections of the slave Gauss points (the others do not enter it at all)
    std::set<int> master_nodes;
    const MasterConfiguration configuration(p.master, x, dofs, p.search_margin);
    for (int f = 0; f < static_cast<int>(p.slave.facets.size()); ++f) {
      const Eigen::MatrixXd xs = slave_points(p.slave, f, x, dofs);
      for (int g = 0; g < xs.rows(); ++g) {
        const MasterPoint m = configuration.project(xs.row(g).transpose());
        master_nodes.insert(m.nodes.begin(), m.nodes.end());
      }
    }
    for (const int node : master_nodes)
      for (int i = 0; i < 3; ++i)
        columns.push_back(dofs.dof(1, node, i));
    for (int a = 0; a < contact->n_unknowns(); ++a)
      columns.push_back(dofs.n_dofs + a);
  }
};

} // namespace

TEST(MortarContact, AugmentedLagrangianTangentEqualsFiniteDifferencesOnACylinder) {
  TangentCase c(ContactMethod::augmented_lagrangian, true);
  Eigen::VectorXd R = Eigen::VectorXd::Zero(c.x.size());
  c.contact->evaluate(c.x, c.dofs.n_dofs, 1.0, R, nullptr);
  const ContactState& s = c.contact->states()[0];
  EXPECT_GT(s.n_active, 5);
  EXPECT_LT(s.n_active, c.contact->pairs()[0].slave.n_points() - 5);
  EXPECT_EQ(s.n_failed, 0);
  EXPECT_LT(tangent_error(*c.contact, c.x, c.dofs.n_dofs, c.columns), 1e-6);
  // the geometric part (70)-(71) matters here: the main part alone is far off
  TangentCase main_only(ContactMethod::augmented_lagrangian, false);
  EXPECT_GT(
      tangent_error(*main_only.contact, main_only.x, main_only.dofs.n_dofs, main_only.columns),
      1e-3);
}

TEST(MortarContact, PenaltyTangentEqualsFiniteDifferencesOnACylinder) {
  TangentCase c(ContactMethod::penalty, true);
  EXPECT_EQ(c.contact->n_unknowns(), 0);
  Eigen::VectorXd R = Eigen::VectorXd::Zero(c.x.size());
  c.contact->evaluate(c.x, c.dofs.n_dofs, 1.0, R, nullptr);
  const ContactState& s = c.contact->states()[0];
  EXPECT_GT(s.n_active, 2);
  EXPECT_LT(s.n_active, c.contact->pairs()[0].slave.n_points() - 2);
  EXPECT_LT(tangent_error(*c.contact, c.x, c.dofs.n_dofs, c.columns), 1e-6);
}

TEST(ContactKinematics, GapVariationsEqualFiniteDifferencesOnACylinder) {
  for (const MasterKind kind : {MasterKind::nurbs, MasterKind::lagrange}) {
    const CylinderScene scene(kind);
    const DofMap dofs = dof_map(scene.bodies);
    const ContactPair pair = scene.pair(ContactMethod::augmented_lagrangian);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.n_dofs);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int d = 0; d < dofs.n_dofs; ++d)
      x[d] = 0.002 * unit(rng);
    for (const int f : {0, 4, 7})
      for (const int g : {0, 14, 35}) {
        auto at = [&](const Eigen::VectorXd& y, double& gap) {
          const MasterConfiguration master(pair.master, y, dofs, 0.5);
          const Eigen::Vector3d xs = slave_points(pair.slave, f, y, dofs).row(g).transpose();
          const MasterPoint m = master.project(xs);
          EXPECT_EQ(m.status, MasterPoint::Status::projected);
          gap = m.projection.gap;
          std::vector<int> slave_dofs;
          for (const int a : pair.slave.facets[f].points)
            for (int i = 0; i < 3; ++i)
              slave_dofs.push_back(dofs.dof(0, pair.slave.nodes[a], i));
          return std::make_pair(contact_kinematics(pair.slave.facets[f].values.row(g).transpose(),
                                                   slave_dofs, m, 1, dofs),
                                m);
        };
        double gap = 0;
        const auto [v, m] = at(x, gap);
        const Eigen::MatrixXd H = gap_second_variation(v, m.projection.frame, gap);
        const double h = 1e-6;
        double first_error = 0, first_norm = 0, second_error = 0, second_norm = 0;
        for (std::size_t j = 0; j < v.dofs.size(); ++j) {
          Eigen::VectorXd xp = x, xm = x;
          xp[v.dofs[j]] += h;
          xm[v.dofs[j]] -= h;
          double gp = 0, gm = 0;
          const auto [vp, mp] = at(xp, gp);
          const auto [vm, mm] = at(xm, gm);
          ASSERT_EQ(vp.dofs, v.dofs);
          ASSERT_EQ(vm.dofs, v.dofs);
          first_error += std::pow((gp - gm) / (2 * h) - v.N[j], 2);
          first_norm += v.N[j] * v.N[j];
          const Eigen::VectorXd dN = (vp.N - vm.N) / (2 * h);
          second_error += (dN - H.col(j)).squaredNorm();
          second_norm += H.col(j).squaredNorm();
        }
        EXPECT_LT(std::sqrt(first_error / first_norm), 1e-7) << "facet " << f << ", point " << g;
        EXPECT_LT(std::sqrt(second_error / second_norm), 1e-6) << "facet " << f << ", point " << g;
      }
  }
}

TEST(MortarContact, TangentEqualsFiniteDifferencesOnARigidNurbsAndALagrangeMaster) {
  for (const MasterKind kind : {MasterKind::rigid_nurbs, MasterKind::lagrange}) {
    TangentCase c(ContactMethod::augmented_lagrangian, true, kind);
    Eigen::VectorXd R = Eigen::VectorXd::Zero(c.x.size());
    c.contact->evaluate(c.x, c.dofs.n_dofs, 1.0, R, nullptr);
    const ContactState& s = c.contact->states()[0];
    EXPECT_GT(s.n_active, 5);
    EXPECT_EQ(s.n_failed, 0);
    EXPECT_LT(tangent_error(*c.contact, c.x, c.dofs.n_dofs, c.columns), 1e-6)
        << (kind == MasterKind::lagrange ? "Lagrange" : "rigid NURBS");
    // Every master's boxes and extraction are built once for all these evaluations; a body's
    // are refitted at each.
    EXPECT_EQ(c.contact->n_master_builds(), 1);
    if (kind == MasterKind::rigid_nurbs) {
      EXPECT_EQ(c.contact->n_master_refits(), 0);
    } else {
      EXPECT_GT(c.contact->n_master_refits(), 10);
    }
  }
}

TEST(MasterConfiguration, LagrangeProjectionCrossesFacetEdgesAndHandlesConvexKinks) {
  // An L1 cylinder: flat facets, convex kinks at their edges. Points outside it project onto
  // the facet below them, or onto the edge where they lie above a kink.
  CylinderScene scene(MasterKind::nurbs);
  const MultiPatch& cylinder = scene.cylinder;
  std::vector<Body> bodies;
  bodies.push_back({"cylinder",
                    discretize(to_lagrange(cylinder, {1, NodePlacement::equispaced, false, ""}),
                               QuadratureChoice::p_plus_1),
                    LinearElastic{LameParameters::from_young_poisson(1.0, 0.3)}});
  const DofMap dofs = dof_map(bodies);
  MasterSurface master;
  master.body = 0;
  master.facets = lagrange_master_facets(bodies[0].mesh, "outer");
  master.reference_nodes = bodies[0].mesh.reference_nodes;
  const MasterConfiguration configuration(master, Eigen::VectorXd::Zero(dofs.n_dofs), dofs, 0.3);
  // the polygon of the facets in the xz-plane (the nodes on y = 0 of the outer surface)
  std::vector<Eigen::Vector2d> polygon;
  for (int a = 0; a < master.reference_nodes.rows(); ++a) {
    const Eigen::Vector3d X = master.reference_nodes.row(a);
    if (std::abs(X.y()) < 1e-12 && std::abs(X.norm() - 1.0) < 1e-12)
      polygon.emplace_back(X.x(), X.z());
  }
  std::sort(polygon.begin(), polygon.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x(); });
  ASSERT_EQ(polygon.size(), 17u);
  auto distance_to_polygon = [&](const Eigen::Vector2d& q) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < polygon.size(); ++k) {
      const Eigen::Vector2d e = polygon[k + 1] - polygon[k];
      const double t = std::clamp((q - polygon[k]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (q - polygon[k] - t * e).norm());
    }
    return d;
  };
  int kinks = 0;
  for (int k = 0; k <= 200; ++k) {
    const double angle = -0.7 + 1.4 * k / 200.0; // from -x through the bottom to +x
    const Eigen::Vector3d x_s(1.05 * std::sin(angle), 0.1, -1.05 * std::cos(angle));
    const MasterPoint m = configuration.project(x_s);
    ASSERT_EQ(m.status, MasterPoint::Status::projected) << "angle " << angle;
    EXPECT_NEAR(m.projection.gap, distance_to_polygon({x_s.x(), x_s.z()}), 1e-12)
        << "angle " << angle;
    const ParametricPoint& xi = m.projection.xi;
    kinks += xi[1] <= 0.0 || xi[1] >= 1.0; // (the facets' second direction runs along the arc)
  }
  EXPECT_GT(kinks, 10); // points above the kinks project onto the edges
  // beyond the master's end: outside
  EXPECT_EQ(configuration.project({1.05 * std::sin(0.9), 0.1, -1.05 * std::cos(0.9)}).status,
            MasterPoint::Status::outside);
}

TEST(MortarContact, AFarSlaveSurfaceIsNotProjectedAndCarriesNothing) {
  CylinderScene scene;
  const DofMap dofs = dof_map(scene.bodies);
  std::vector<ContactPair> pairs;
  pairs.push_back(scene.pair(ContactMethod::augmented_lagrangian));
  MortarContact contact(std::move(pairs), dofs);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.n_dofs + contact.n_unknowns());
  for (const int node : contact.pairs()[0].slave.nodes)
    x[dofs.dof(0, node, 0)] = 10.0; // the block moved 10 away along x
  x.tail(contact.n_unknowns()).setConstant(-0.5);
  Eigen::VectorXd R = Eigen::VectorXd::Zero(x.size());
  std::vector<Eigen::Triplet<double>> K;
  contact.evaluate(x, dofs.n_dofs, 1.0, R, &K);
  const ContactState& s = contact.states()[0];
  EXPECT_EQ(s.n_far, 9 * 36);
  EXPECT_EQ(s.n_projected + s.n_outside + s.n_failed, 0);
  EXPECT_EQ(s.n_active, 0);
  EXPECT_EQ(R.head(dofs.n_dofs).norm(), 0.0);
  // the multipliers' equations: -lambda_A A_A / eps_N
  const ContactPair& pair = contact.pairs()[0];
  for (int a = 0; a < pair.slave.n_points(); ++a)
    EXPECT_NEAR(R[dofs.n_dofs + a], 0.5 * pair.slave.areas[a] / pair.eps_N, 1e-15);
  // the tangent: their diagonals, and the zeros that hold the pattern of every active set
  std::size_t nonzero = 0;
  for (const Eigen::Triplet<double>& t : K)
    if (t.value() != 0.0) {
      ++nonzero;
      EXPECT_EQ(t.row(), t.col());
      EXPECT_GE(t.row(), dofs.n_dofs);
    }
  EXPECT_EQ(nonzero, static_cast<std::size_t>(pair.slave.n_points()));
}

TEST(MortarContact, FarSlavePointsAreLeftOutLikeOutsideOnes) {
  // The narrow cylinder of the next test with a search margin of 0.02: the Gauss points with
  // |y| > 0.075 + 0.02 are far instead of outside. Far or outside, they are left out of the
  // weighted gaps alone: the state is the same (a far point once made its whole control point
  // inactive, though the rest of its support penetrates).
  CylinderScene scene(MasterKind::nurbs, 0.15);
  const DofMap dofs = dof_map(scene.bodies);
  std::array<ContactState, 2> states;
  for (const double margin : {0.0, 0.02}) {
    std::vector<ContactPair> pairs;
    pairs.push_back(scene.pair(ContactMethod::augmented_lagrangian));
    pairs[0].search_margin = margin; // 0: the default
    MortarContact contact(std::move(pairs), dofs);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.n_dofs + contact.n_unknowns());
    x.tail(contact.n_unknowns()).setConstant(-0.01);
    Eigen::VectorXd R = Eigen::VectorXd::Zero(x.size());
    contact.evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
    states[margin > 0] = contact.states()[0];
  }
  EXPECT_EQ(states[0].n_far, 0);
  EXPECT_GT(states[1].n_far, 0);
  EXPECT_EQ(states[1].n_far + states[1].n_outside, states[0].n_outside);
  EXPECT_GT(states[0].n_active, 0);
  EXPECT_EQ(states[1].n_active, states[0].n_active);
  EXPECT_EQ(states[1].active, states[0].active);
  EXPECT_LT((states[1].weighted_gap - states[0].weighted_gap).norm(), 1e-15);
  EXPECT_LT((states[1].projected_area - states[0].projected_area).norm(), 1e-15);
}

TEST(MortarContact, SlavePointsOutsideTheMasterAreLeftOutOfTheWeightedGaps) {
  // The cylinder is 0.15 wide (|y| <= 0.075), the block's face 0.6 (|y| <= 0.3): Gauss points
  // with |y| > 0.075 project outside the master and are left out of both integrals of (42).
  CylinderScene scene(MasterKind::nurbs, 0.15);
  const DofMap dofs = dof_map(scene.bodies);
  std::vector<ContactPair> pairs;
  pairs.push_back(scene.pair(ContactMethod::augmented_lagrangian));
  MortarContact contact(std::move(pairs), dofs);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.n_dofs + contact.n_unknowns());
  Eigen::VectorXd R = Eigen::VectorXd::Zero(x.size());
  contact.evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
  const ContactState& s = contact.states()[0];
  const SlaveSurface& slave = contact.pairs()[0].slave;
  EXPECT_GT(s.n_outside, 0);
  EXPECT_GT(s.n_projected, 0);
  EXPECT_EQ(s.n_outside + s.n_projected, 9 * 36) << s.n_far << " far, " << s.n_failed << " failed";
  const BodyDiscretization& mesh = scene.bodies[0].mesh;
  int edge_points = 0;
  for (int a = 0; a < slave.n_points(); ++a) {
    const double y = mesh.reference_nodes(slave.nodes[a], 1);
    if (std::abs(y) > 0.29) { // the edge rows' support, 0.1 <= |y| <= 0.3: nothing projects
      ++edge_points;
      EXPECT_EQ(s.projected_area[a], 0.0);
      EXPECT_FALSE(s.active[a]);
    } else { // the others project in part
      EXPECT_GT(s.projected_area[a], 0.0);
      EXPECT_LT(s.projected_area[a], slave.areas[a]);
    }
  }
  EXPECT_EQ(edge_points, 10);
  // recompute one partly projected control point's g_NA from its projected Gauss points
  const MasterConfiguration master(contact.pairs()[0].master, x, dofs, 1.0);
  for (int a = 0; a < slave.n_points(); ++a) {
    if (!(s.projected_area[a] > 0 && s.projected_area[a] < slave.areas[a] - 1e-12))
      continue;
    double gap = 0, area = 0;
    for (int f = 0; f < static_cast<int>(slave.facets.size()); ++f) {
      const SlaveFacet& facet = slave.facets[f];
      const Eigen::MatrixXd xs = slave_points(slave, f, x, dofs);
      for (std::size_t k = 0; k < facet.points.size(); ++k) {
        if (facet.points[k] != a)
          continue;
        for (int g = 0; g < xs.rows(); ++g) {
          const MasterPoint m = master.project(xs.row(g).transpose());
          if (m.status != MasterPoint::Status::projected)
            continue;
          gap += facet.values(g, k) * facet.weights[g] * m.projection.gap;
          area += facet.values(g, k) * facet.weights[g];
        }
      }
    }
    EXPECT_NEAR(s.projected_area[a], area, 1e-15);
    EXPECT_NEAR(s.weighted_gap[a], gap / area, 1e-14);
  }
}

TEST(MortarContact, TangentEqualsFiniteDifferencesAtTheConvexKinksOfATrilinearMaster) {
  // A trilinear slab (the N1 master: C0 at every knot line, cut into its C1 pieces) whose top has
  // a valley along y at x = 0 (its middle control points lowered by 0.5); a block's bottom face
  // 0.05 below the valley line: seen from inside the slab the valley is a convex kink, and the
  // Gauss points near x = 0 project onto neither facet but onto the valley line, the others
  // onto the facets. Every point penetrates, every control point is active.
  const BlockOnValley scene;
  const std::vector<Body>& bodies = scene.bodies;
  const DofMap dofs = dof_map(bodies);
  std::vector<ContactPair> pairs;
  pairs.push_back(scene.pair());
  EXPECT_EQ(pairs[0].master.patches.size(), 4u); // 2 x 2 C1 pieces
  MortarContact contact(std::move(pairs), dofs);
  const int n = dofs.n_dofs + contact.n_unknowns();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int d = 0; d < dofs.n_dofs; ++d)
    x[d] = 0.002 * unit(rng);
  const ContactPair& p = contact.pairs()[0];
  Eigen::VectorXd R = Eigen::VectorXd::Zero(n);
  contact.evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
  for (int a = 0; a < p.slave.n_points(); ++a) // every control point active
    x[dofs.n_dofs + a] = -p.eps_N * contact.states()[0].weighted_gap[a] - 0.05;
  std::vector<int> columns;
  for (int d = 0; d < n; ++d)
    columns.push_back(d);
  int kinks = 0;
  const MasterConfiguration configuration(p.master, x, dofs, p.search_margin);
  for (int f = 0; f < static_cast<int>(p.slave.facets.size()); ++f) {
    const Eigen::MatrixXd xs = slave_points(p.slave, f, x, dofs);
    for (int g = 0; g < xs.rows(); ++g) {
      const MasterPoint m = configuration.project(xs.row(g).transpose());
      EXPECT_EQ(m.status, MasterPoint::Status::projected);
      if (m.kink) {
        ++kinks;
        EXPECT_EQ(m.kink_direction, 1); // along the valley (y)
        EXPECT_LT(m.projection.gap, 0.0);
        EXPECT_NEAR(m.projection.frame.point.x(), 0.0, 0.01);
      }
    }
  }
  EXPECT_GT(kinks, 6);
  EXPECT_EQ(contact.states()[0].n_active, p.slave.n_points());
  const double error = tangent_error(contact, x, dofs.n_dofs, columns);
  EXPECT_LT(error, 1e-6);
}

TEST(MasterConfiguration, ASlavePointKeepsItsPieceAcrossAConcaveKinkWithinTheHysteresis) {
  // The trilinear slab of the test above, its top a valley along y at x = 0 (z = -0.5 + 0.5|x|),
  // seen from above: a concave kink. The point (0.15, 0.1, -0.3) is nearest to the right piece
  // (gap 0.125 / sqrt(1.25)); its projection onto the left piece, continued across the valley,
  // lies 0.04 beyond it in x (0.04 sqrt(1.25) in the plane), gap 0.275 / sqrt(1.25).
  const MultiPatch slab = valley_slab();
  std::vector<Body> bodies;
  bodies.push_back({"slab", discretize(slab, QuadratureChoice::p_plus_1),
                    LinearElastic{LameParameters::from_young_poisson(1.0, 0.3)}});
  int n_global = 0;
  MasterSurface master;
  master.body = 0;
  master.patches = master_patches(slab, global_control_points(slab, n_global), "zmax");
  const DofMap dofs = dof_map(bodies);
  const MasterConfiguration configuration(master, Eigen::VectorXd::Zero(dofs.n_dofs), dofs, 1.0);
  const double root = std::sqrt(1.25);
  const MasterPoint left = configuration.project({-0.5, 0.1, -0.2});
  ASSERT_EQ(left.status, MasterPoint::Status::projected);
  ASSERT_GT(left.projection.frame.normal.x(), 0.0); // the left piece, rising to x = -1
  const Eigen::Vector3d x_s(0.15, 0.1, -0.3);
  const MasterPoint nearest = configuration.project(x_s);
  EXPECT_LT(nearest.projection.frame.normal.x(), 0.0);
  EXPECT_NEAR(nearest.projection.gap, 0.125 / root, 1e-12);
  EXPECT_NE(nearest.piece.index, left.piece.index);
  for (const double reach : {0.1, 0.01}) {
    const MasterPoint kept = configuration.project(x_s, left.piece, reach);
    ASSERT_EQ(kept.status, MasterPoint::Status::projected);
    if (reach > 0.04 * root) { // within the hysteresis: still the left piece, continued
      EXPECT_EQ(kept.piece.index, left.piece.index);
      EXPECT_NEAR(kept.projection.gap, 0.275 / root, 1e-12);
      EXPECT_NEAR(kept.projection.frame.point.x(), 0.04, 1e-12);
      EXPECT_NEAR(kept.values.sum(), 1.0, 1e-12); // the continued basis, with its nodes
      EXPECT_EQ(kept.nodes.size(), 4u);
    } else { // beyond it: the nearest piece takes over
      EXPECT_EQ(kept.piece.index, nearest.piece.index);
      EXPECT_NEAR(kept.projection.gap, 0.125 / root, 1e-12);
    }
  }
}

TEST(MortarContact, TheKinkHysteresisReachesFartherOnABilinearMaster) {
  // Unset (negative), the reach is 0.15 of the largest slave facet on a master of bilinear pieces
  // (the trilinear valley slab), a tenth on curved ones (the L2 and the NURBS cylinder); a value
  // given stays.
  auto reach = [](ContactPair pair, const std::vector<Body>& bodies) {
    const DofMap dofs = dof_map(bodies);
    MortarContact contact({std::move(pair)}, dofs);
    return contact.pairs()[0].kink_hysteresis / contact.pairs()[0].slave.largest_facet;
  };
  const BlockOnValley valley;
  EXPECT_DOUBLE_EQ(reach(valley.pair(), valley.bodies), 0.15);
  for (const MasterKind kind : {MasterKind::lagrange, MasterKind::nurbs}) {
    const CylinderScene cylinder(kind);
    EXPECT_DOUBLE_EQ(reach(cylinder.pair(ContactMethod::augmented_lagrangian), cylinder.bodies),
                     0.1);
  }
  ContactPair given = valley.pair();
  given.kink_hysteresis = 0.02;
  const DofMap dofs = dof_map(valley.bodies);
  MortarContact contact({given}, dofs);
  EXPECT_EQ(contact.pairs()[0].kink_hysteresis, 0.02);
}

TEST(MortarContact, ItsDiscreteStateNamesTheMasterPieceOfEverySlavePoint) {
  // The block of the kink test above on the trilinear valley slab (2 x 2 C1 pieces), every
  // control point active; moved 0.4 along x, the points left of the valley go beyond the
  // hysteresis' reach onto the right pieces: the flags stay, the branches change (Newton's line
  // search lets such an update through as a new branch). With tensile multipliers nothing is
  // active, and the pieces are the same.
  const BlockOnValley scene;
  const std::vector<Body>& bodies = scene.bodies;
  const DofMap dofs = dof_map(bodies);
  std::vector<ContactPair> pairs;
  pairs.push_back(scene.pair());
  pairs.back().eps_N = 10; // (lambda_hat_A = 10 + 10 g_NA > 0 for these gaps: tensile)
  MortarContact contact(std::move(pairs), dofs);
  const int n_points = contact.pairs()[0].slave.n_points();
  const std::size_t n_gauss = contact.pairs()[0].slave.facets.size() * 36;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.n_dofs + contact.n_unknowns());
  Eigen::VectorXd R = Eigen::VectorXd::Zero(x.size());
  auto evaluate = [&](double lambda) { // (a trial from the last one, accepted)
    x.tail(contact.n_unknowns()).setConstant(lambda);
    R.setZero();
    contact.accept();
    contact.evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
    return contact.discrete_state();
  };
  contact.begin_increment();
  const DiscreteState before = evaluate(-1.0);
  ASSERT_EQ(before.flags, std::vector<char>(n_points, 1));
  ASSERT_EQ(before.branches.size(), n_gauss);
  int on_pieces = 0; // the others project onto the valley line (a convex kink, no piece)
  for (const int piece : before.branches) {
    EXPECT_TRUE(piece >= -1 && piece < 4) << piece;
    on_pieces += piece >= 0;
  }
  EXPECT_GT(on_pieces, static_cast<int>(n_gauss) / 2);
  for (int a = 0; a < bodies[0].mesh.n_nodes(); ++a)
    x[dofs.dof(0, a, 0)] = 0.4;
  const DiscreteState after = evaluate(-1.0);
  EXPECT_EQ(after.flags, before.flags);
  int moved = 0;
  for (std::size_t g = 0; g < n_gauss; ++g)
    moved += after.branches[g] != before.branches[g];
  EXPECT_GT(moved, 0);
  EXPECT_LT(moved, static_cast<int>(n_gauss));
  const DiscreteState open = evaluate(10.0);
  EXPECT_EQ(open.flags, std::vector<char>(n_points, 0));
  EXPECT_EQ(open.branches, after.branches) << "the pieces do not depend on the active set";
}

TEST(MortarContact, TheOpenSupportRuleIsASettingThatKeepsNurbsPointsOf41) {
  // The block lowered 0.05 off the cylinder, every gap open, with compressive multipliers
  // lambda_A = -1: lambda_hat_A = -1 + 10 g_NA <= 0 makes them active by (41). The open-support
  // rule (for Lagrange slaves) would drop them all: no support has been touched.
  CylinderScene scene;
  const DofMap dofs = dof_map(scene.bodies);
  std::array<int, 2> active{-1, -1};
  int n_points = 0;
  for (const bool open_support : {false, true}) {
    std::vector<ContactPair> pairs;
    pairs.push_back(scene.pair(ContactMethod::augmented_lagrangian));
    pairs[0].active_set.open_support = open_support;
    MortarContact contact(std::move(pairs), dofs);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.n_dofs + contact.n_unknowns());
    for (const int node : contact.pairs()[0].slave.nodes)
      x[dofs.dof(0, node, 2)] = -0.05;
    x.tail(contact.n_unknowns()).setConstant(-1.0);
    n_points = contact.pairs()[0].slave.n_points();
    Eigen::VectorXd R = Eigen::VectorXd::Zero(x.size());
    contact.begin_increment();
    contact.evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
    const ContactState& s = contact.states()[0];
    EXPECT_GT(s.weighted_gap.minCoeff(), 0.0);
    EXPECT_LT(s.weighted_gap.maxCoeff(), 0.1);
    active[open_support] = s.n_active;
  }
  EXPECT_EQ(active[0], n_points);
  EXPECT_EQ(active[1], 0);
}

namespace {

/// The block of CylinderScene lowered 0.05 off the cylinder (every gap open, 0 < g_NA < 0.1) and
/// the active flags set through the multipliers: lambda_A = -1 makes every control point active
/// by (41), lambda_A = 2 none. Each evaluation returns the active count: first() is a solve's
/// first trial, next() a trial from the last one accepted, again() a trial that replaces the last.
struct SwitchingCase {
  CylinderScene scene;
  DofMap dofs = dof_map(scene.bodies);
  std::unique_ptr<MortarContact> contact;
  Eigen::VectorXd x;
  explicit SwitchingCase(int hold_after, double growth_limit = 0.7, double release_limit = 0.7) {
    std::vector<ContactPair> pairs;
    pairs.push_back(scene.pair(ContactMethod::augmented_lagrangian));
    pairs[0].active_set.hold_after = hold_after;
    pairs[0].active_set.growth_limit = growth_limit;
    pairs[0].active_set.release_limit = release_limit;
    contact = std::make_unique<MortarContact>(std::move(pairs), dofs);
    x.setZero(dofs.n_dofs + contact->n_unknowns());
    for (const int node : contact->pairs()[0].slave.nodes)
      x[dofs.dof(0, node, 2)] = -0.05;
  }
  static Eigen::VectorXd multipliers(int n, bool active) {
    return Eigen::VectorXd::Constant(n, active ? -1.0 : 2.0);
  }
  int first(bool active) { return first(multipliers(contact->n_unknowns(), active)); }
  int next(bool active) { return next(multipliers(contact->n_unknowns(), active)); }
  int again(bool active) { return again(multipliers(contact->n_unknowns(), active)); }
  int first(const Eigen::VectorXd& lambda) {
    contact->begin_increment();
    return again(lambda);
  }
  int next(const Eigen::VectorXd& lambda) {
    contact->accept();
    return again(lambda);
  }
  int again(const Eigen::VectorXd& lambda) {
    x.tail(contact->n_unknowns()) = lambda;
    Eigen::VectorXd R = Eigen::VectorXd::Zero(x.size());
    contact->evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
    return contact->states()[0].n_active;
  }
};

} // namespace

TEST(MortarContact, APointThatSwitchedTwiceIsHeldUntilReleased) {
  // The anti-cycling rule: on, off, on, and the third switch (off) is refused while the rule
  // is on; release_held() then reports the held points and lets go of them.
  for (const int hold_after : {0, 2}) {
    SwitchingCase c(hold_after);
    const int n = c.contact->pairs()[0].slave.n_points();
    EXPECT_EQ(c.first(true), n);
    EXPECT_EQ(c.next(false), 0);
    EXPECT_EQ(c.next(true), n);
    if (hold_after == 0) {
      EXPECT_EQ(c.next(false), 0);
      EXPECT_FALSE(c.contact->release_held());
      continue;
    }
    EXPECT_EQ(c.next(false), n) << "held";
    EXPECT_NE(c.contact->status().find(std::to_string(n) + " held"), std::string::npos)
        << c.contact->status();
    EXPECT_TRUE(c.contact->release_held());
    EXPECT_EQ(c.again(false), 0) << "let go: (41) again";
    EXPECT_FALSE(c.contact->release_held());
    // a new solve counts from zero
    EXPECT_EQ(c.first(true), n);
    EXPECT_EQ(c.next(false), 0);
  }
}

TEST(MortarContact, EstablishingContactLetsGoOfTheMostTensilePointsFirst) {
  // A step that starts with no active point, whose next iterate closes every point (the growth
  // limit off), and whose multipliers then turn tensile: lambda_A = 100 at every other control
  // point, 10 at the rest. (41) lets go of all of them at once; the release limit only of the
  // most tensile (lambda_hat_A >= 0.7 of the largest); the others at the next evaluation.
  for (const double release_limit : {0.0, 0.7}) {
    SwitchingCase c(0, 0.0, release_limit);
    const int n = c.contact->pairs()[0].slave.n_points();
    Eigen::VectorXd tensile = Eigen::VectorXd::Constant(n, 10.0);
    for (int a = 0; a < n; a += 2)
      tensile[a] = 100.0;
    const int most_tensile = (n + 1) / 2;
    EXPECT_EQ(c.first(false), 0); // a cold start
    EXPECT_EQ(c.next(true), n);
    if (release_limit == 0.0) {
      EXPECT_EQ(c.next(tensile), 0);
      continue;
    }
    EXPECT_EQ(c.next(tensile), n - most_tensile);
    const std::vector<char>& active = c.contact->states()[0].active;
    for (int a = 0; a < n; ++a)
      EXPECT_EQ(active[a], a % 2) << a;
    EXPECT_FALSE(
        c.contact->release_held()); // (nothing held: the limit is not the anti-cycling rule)
    EXPECT_EQ(c.next(tensile), 0) << "the others at the next evaluation";
    // a step that starts in contact obeys (41) from its first iteration
    EXPECT_EQ(c.first(true), n);
    EXPECT_EQ(c.next(tensile), 0);
  }
}

TEST(MortarContact, ARejectedEvaluationLeavesNoTrace) {
  // on, off, then a rejected trial that switches on again (the second switch) and its
  // replacement that stays off: the replacement continues from the iterate before the trial,
  // so the point has switched once, not three times, and is not held.
  SwitchingCase c(2);
  const int n = c.contact->pairs()[0].slave.n_points();
  EXPECT_EQ(c.first(true), n);
  EXPECT_EQ(c.next(false), 0);
  EXPECT_EQ(c.next(true), n); // the trial
  EXPECT_EQ(c.again(false), 0);
  EXPECT_FALSE(c.contact->release_held());
  EXPECT_EQ(c.next(true), n); // the second switch
  EXPECT_EQ(c.next(false), n) << "the third is held";
}

TEST(MortarContact, ARollBackBeforeAnyCommitStartsFromTheEmptyHistory) {
  // A relaxation in a run's first step rolls back before any state was committed: the trial
  // after it is that of a new contribution (the committed history exists from construction;
  // the sanitizer build checks that nothing freed is read).
  const BlockOnValley scene;
  const DofMap dofs = dof_map(scene.bodies);
  MortarContact fresh({scene.pair()}, dofs), rolled({scene.pair()}, dofs);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.n_dofs + fresh.n_unknowns());
  x.tail(fresh.n_unknowns()).setConstant(-1.0);
  Eigen::VectorXd R_fresh = Eigen::VectorXd::Zero(x.size()), R = R_fresh;
  fresh.begin_increment();
  fresh.evaluate(x, dofs.n_dofs, 1.0, R_fresh, nullptr);
  rolled.roll_back();
  rolled.restore_history(rolled.committed_history());
  rolled.begin_increment();
  rolled.evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
  EXPECT_EQ(R, R_fresh);
  EXPECT_EQ(rolled.discrete_state(), fresh.discrete_state());
}

TEST(MortarContact, ARestoredHistoryUndoesALaterCommit) {
  // The block of the discrete-state test, committed where it stands and its history copied; then
  // moved 0.4 along x (onto the valley's right pieces) and that state committed. With the copy
  // restored, a solve's first trial at the first position repeats the first discrete state.
  const BlockOnValley scene;
  const DofMap dofs = dof_map(scene.bodies);
  MortarContact contact({scene.pair()}, dofs);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.n_dofs + contact.n_unknowns());
  x.tail(contact.n_unknowns()).setConstant(-1.0);
  Eigen::VectorXd R = Eigen::VectorXd::Zero(x.size());
  contact.begin_increment();
  contact.evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
  contact.accept();
  contact.commit();
  const DiscreteState committed = contact.discrete_state();
  const std::any saved = contact.committed_history();
  Eigen::VectorXd moved = x;
  for (int a = 0; a < scene.bodies[0].mesh.n_nodes(); ++a)
    moved[dofs.dof(0, a, 0)] = 0.4;
  contact.begin_increment();
  contact.evaluate(moved, dofs.n_dofs, 1.0, R, nullptr);
  ASSERT_NE(contact.discrete_state().branches, committed.branches);
  contact.accept();
  contact.commit();
  contact.restore_history(saved);
  contact.begin_increment();
  contact.evaluate(x, dofs.n_dofs, 1.0, R, nullptr);
  EXPECT_EQ(contact.discrete_state(), committed);
}
