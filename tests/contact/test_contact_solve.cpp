// Contact solved with the analysis: the contact patch test, exact enforcement and independence of
// eps_N, quadratic convergence.
#include "analysis/static_solver.hpp"
#include "contact/mortar_contact.hpp"
#include "geometry/constructors.hpp"
#include "geometry/refinement.hpp"

#include <gtest/gtest.h>

#include <sstream>

using namespace mortise;

namespace {

MultiPatch refined_block(const Eigen::Vector3d& origin, const Eigen::Vector3d& size, int n_xy) {
  MultiPatch block = box(origin, size);
  for (int d = 0; d < 2; ++d)
    block.patches[0] =
        refine(block.patches[0], d, 1, uniform_split_knots(block.patches[0].knot_vector(d), n_xy));
  return block;
}

/// Bodies, their conditions and loads, and contact pairs.
struct ContactProblem {
  std::vector<Body> bodies;
  LoadCase loads;
  std::vector<ContactPair> pairs;
};

/// Two unit-square blocks stacked in z (lower z in [0, 0.5], upper z in [0.5, 1]), degree 2 in x
/// and y with n_lower and n_upper elements per direction, uniform pressure p on the top. The
/// exact solution is uniaxial stress: contact pressure p everywhere.
ContactProblem stacked_blocks(int n_lower, int n_upper, int n_gauss, double p, double eps_N) {
  ContactProblem s;
  s.bodies.push_back(
      {"lower",
       discretize(refined_block({0, 0, 0}, {1, 1, 0.5}, n_lower), QuadratureChoice::p_plus_1),
       LinearElastic{LameParameters::from_young_poisson(1.0, 0.3)}});
  const MultiPatch upper = refined_block({0, 0, 0.5}, {1, 1, 0.5}, n_upper);
  s.bodies.push_back({"upper", discretize(upper, QuadratureChoice::p_plus_1),
                      LinearElastic{LameParameters::from_young_poisson(1.0, 0.3)}});
  for (int b = 0; b < 2; ++b) {
    const BodyDiscretization& mesh = s.bodies[b].mesh;
    s.loads.displacements.push_back({b, mesh.boundary_nodes("xmin"), 0, 0.0, {}});
    s.loads.displacements.push_back({b, mesh.boundary_nodes("ymin"), 1, 0.0, {}});
  }
  s.loads.displacements.push_back({0, s.bodies[0].mesh.boundary_nodes("zmin"), 2, 0.0, {}});
  FaceLoad pressure;
  pressure.body = 1;
  pressure.face = "zmax";
  pressure.magnitude = p;
  s.loads.face_loads.push_back(pressure);
  ContactPair pair;
  pair.name = "blocks";
  pair.slave = slave_surface(s.bodies[1].mesh, 1, "zmin", n_gauss);
  int n_global = 0;
  const MultiPatch lower = refined_block({0, 0, 0}, {1, 1, 0.5}, n_lower);
  pair.master.name = "lower/zmax";
  pair.master.body = 0;
  pair.master.patches = master_patches(lower, global_control_points(lower, n_global), "zmax");
  pair.eps_N = eps_N;
  s.pairs.push_back(std::move(pair));
  return s;
}

struct Solved {
  bool converged = false;
  Eigen::VectorXd multipliers;
  ContactState state;
  Eigen::VectorXd x;
  std::vector<IterationRecord> iterations;
  std::string log;
};

Solved solve(ContactProblem& s, int steps = 1) {
  const DofMap dofs = dof_map(s.bodies);
  MortarContact contact(s.pairs, dofs);
  StaticSolver solver(s.bodies, s.loads, NewtonSettings{});
  solver.add_contribution(contact);
  std::ostringstream log;
  Solved result;
  const StepRecord last = solver.run(
      steps, [&](const StepRecord& r) { result.iterations = r.iterations; }, Verbosity::verbose,
      log);
  result.converged = last.converged;
  result.log = log.str();
  result.x = solver.displacement();
  result.multipliers = solver.displacement().tail(contact.n_unknowns());
  result.state = contact.states()[0];
  return result;
}

double largest_pressure_error(const Solved& r, double p) {
  double error = 0.0;
  for (int a = 0; a < r.multipliers.size(); ++a)
    error = std::max(error, std::abs(-r.multipliers[a] / p - 1.0));
  return error;
}

} // namespace

TEST(ContactSolve, PatchTestMatchingMeshesGivesTheExactPressure) {
  const double p = 0.01;
  ContactProblem s = stacked_blocks(2, 2, 6, p, 10.0);
  const Solved r = solve(s);
  ASSERT_TRUE(r.converged) << r.log;
  EXPECT_EQ(r.state.n_active, s.pairs[0].slave.n_points());
  EXPECT_LT(largest_pressure_error(r, p), 1e-8);
  // the total contact force is the applied load
  EXPECT_NEAR(r.state.force.z(), p, 1e-10);
}

TEST(ContactSolve, PatchTestNonMatchingMeshesConvergesWithTheGaussPoints) {
  const double p = 0.01;
  std::vector<double> errors;
  for (const int n_gauss : {2, 6, 12}) {
    ContactProblem s = stacked_blocks(3, 2, n_gauss, p, 10.0);
    const Solved r = solve(s);
    ASSERT_TRUE(r.converged) << r.log;
    errors.push_back(largest_pressure_error(r, p));
  }
  EXPECT_LT(errors[1], 0.01);
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
}

namespace {

/// A block (degree 2, 3 x 3 elements on its top, the slave) pushed up by 0.02 against the outer
/// surface of a cylindrical shell (the master, curved, C0 at its bottom line), fixed on its inner
/// surface; the gap is 0.001 at the start. Neo-Hookean bodies.
ContactProblem block_on_cylinder(double eps_N,
                                 ContactMethod method = ContactMethod::augmented_lagrangian,
                                 bool rigid_master = false) {
  ContactProblem s;
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const MultiPatch block = refined_block({-0.3, -0.3, -1.301}, {0.6, 0.6, 0.3}, 3);
  MultiPatch cylinder = cylindrical_shell_sector({0, 0, 0}, 0.8, {0.2}, 1.6, 1.0);
  cylinder.patches[0] = refine_uniformly(refine_uniformly(cylinder.patches[0], 0, 8), 2, 4);
  s.bodies.push_back({"block", discretize(block, QuadratureChoice::p_plus_1), NeoHookean{lame}});
  s.bodies.push_back(
      {"cylinder", discretize(cylinder, QuadratureChoice::p_plus_1), NeoHookean{lame}});
  for (int i = 0; i < 3; ++i) {
    s.loads.displacements.push_back(
        {0, s.bodies[0].mesh.boundary_nodes("zmin"), i, i == 2 ? 0.02 : 0.0, {}});
    s.loads.displacements.push_back({1, s.bodies[1].mesh.boundary_nodes("inner"), i, 0.0, {}});
  }
  ContactPair pair;
  pair.name = "block-cylinder";
  pair.slave = slave_surface(s.bodies[0].mesh, 0, "zmax", 6);
  int n_global = 0;
  pair.master.name = "cylinder/outer";
  pair.master.body = rigid_master ? -1 : 1;
  pair.master.patches = master_patches(cylinder,
                                       rigid_master ? std::vector<std::vector<int>>{}
                                                    : global_control_points(cylinder, n_global),
                                       "outer");
  pair.eps_N = eps_N;
  pair.method = method;
  s.pairs.push_back(std::move(pair));
  return s;
}

} // namespace

TEST(ContactSolve, AugmentedLagrangianEnforcesExactlyAndDoesNotDependOnEpsN) {
  ContactProblem reference_scene = block_on_cylinder(10.0);
  const Solved reference = solve(reference_scene, 2);
  ASSERT_TRUE(reference.converged) << reference.log;
  const ContactState& s = reference.state;
  ASSERT_GT(s.n_active, 3);
  ASSERT_LT(s.n_active, reference_scene.pairs[0].slave.n_points());
  EXPECT_EQ(s.n_failed, 0);
  for (int a = 0; a < static_cast<int>(s.active.size()); ++a) {
    if (s.active[a]) // exact enforcement: |g_NA| below 1e-10 times the body size (1)
      EXPECT_LT(std::abs(s.weighted_gap[a]), 1e-10) << "control point " << a;
    else // and the inactive ones are open and carry nothing
      EXPECT_EQ(reference.multipliers[a], 0.0);
  }
  EXPECT_LT(s.force.z(), 0.0); // the cylinder pushes the block down
  for (const double eps_N : {0.1, 1e4}) {
    ContactProblem scene = block_on_cylinder(eps_N);
    const Solved r = solve(scene, 2);
    ASSERT_TRUE(r.converged) << "eps_N " << eps_N << "\n" << r.log;
    EXPECT_LT((r.x - reference.x).norm(), 1e-8 * reference.x.norm()) << "eps_N " << eps_N;
  }
}

TEST(ContactSolve, NewtonConvergesQuadraticallyOnceTheActiveSetSettles) {
  ContactProblem scene = block_on_cylinder(10.0);
  const Solved r = solve(scene, 2);
  ASSERT_TRUE(r.converged) << r.log;
  const auto& it = r.iterations;
  ASSERT_GE(it.size(), 4u);
  // the last three residuals: r_k+1 ~ r_k^2 (relative to the first)
  const std::size_t k = it.size() - 1;
  const double r0 = it[k - 2].residual / it[0].residual;
  const double r1 = it[k - 1].residual / it[0].residual;
  const double r2 = it[k].residual / it[0].residual;
  EXPECT_GT(std::log(r2 / r1) / std::log(r1 / r0), 1.8) << r.log;
}

TEST(ContactSolve, PenaltyPenetrationFallsAsOneOverEpsN) {
  ContactProblem al_scene = block_on_cylinder(10.0);
  const Solved al = solve(al_scene, 2);
  ASSERT_TRUE(al.converged) << al.log;
  std::vector<double> penetration, distance;
  // (large enough for the active set to be the AL one: then the penalty answer is the AL one
  // plus O(1 / eps_N))
  for (const double eps_N : {1e4, 1e5}) {
    ContactProblem scene = block_on_cylinder(eps_N, ContactMethod::penalty);
    const Solved r = solve(scene, 2);
    ASSERT_TRUE(r.converged) << "eps_N " << eps_N << "\n" << r.log;
    EXPECT_EQ(r.multipliers.size(), 0);
    penetration.push_back(-r.state.weighted_gap.minCoeff());
    EXPECT_EQ(r.state.active, al.state.active) << "eps_N " << eps_N;
    const Eigen::VectorXd u_al = al.x.head(r.x.size()); // the displacements
    distance.push_back((r.x - u_al).norm() / u_al.norm());
  }
  // g_NA = lambda / eps_N on the active set, lambda about fixed: ten times eps_N, a tenth of it
  EXPECT_GT(penetration[0], 0.0);
  EXPECT_NEAR(penetration[0] / penetration[1], 10.0, 1.0);
  // and the penalty answer approaches the AL one at the same rate
  EXPECT_NEAR(distance[0] / distance[1], 10.0, 1.5);
}

TEST(ContactSolve, ARigidNurbsMasterEnforcesExactly) {
  ContactProblem scene = block_on_cylinder(10.0, ContactMethod::augmented_lagrangian, true);
  ASSERT_TRUE(scene.pairs[0].master.rigid());
  const Solved r = solve(scene, 2);
  ASSERT_TRUE(r.converged) << r.log;
  const ContactState& s = r.state;
  EXPECT_GT(s.n_active, 3);
  for (int a = 0; a < static_cast<int>(s.active.size()); ++a) {
    if (s.active[a]) {
      EXPECT_LT(std::abs(s.weighted_gap[a]), 1e-10) << "control point " << a;
    }
  }
  // a rigid cylinder takes the whole approach: the block is pressed harder than by the
  // deformable one
  ContactProblem deformable = block_on_cylinder(10.0);
  const Solved d = solve(deformable, 2);
  ASSERT_TRUE(d.converged) << d.log;
  EXPECT_LT(s.force.z(), d.state.force.z());
  EXPECT_LT(s.force.z(), 0.0);
}
