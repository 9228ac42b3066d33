// The Hertz benchmark (benchmarks.md sect. 1) through the sample scenes, as `mortise analyze`
// runs them: N2 on the graded mesh against the exact solution, and the same with L2.
#include "analysis/io/scene_file.hpp"
#include "analysis/phase_times.hpp"
#include "contact/io/contact_results.hpp"
#include "geometry/io/file_utilities.hpp"
#include "support/text.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

using namespace mortise;

namespace {

struct HertzRun {
  bool converged = false;
  std::string log;
  ContactState state;
  ProfileSummary profile;
  double size = 1.0;             ///< the body's size (the sphere's radius)
  StaticSolver::Balance balance; ///< the supports' and loads' share of the force balance
  int cutbacks = 0, iterations = 0;
};

HertzRun solve(Scene& scene) {
  ContactScene contact_scene = read_contact(scene);
  StaticSolver solver(scene.bodies, scene.loads, scene.newton, scene.linear_solver);
  MortarContact contact(std::move(contact_scene.pairs), solver.dofs());
  solver.add_contribution(contact);
  std::ostringstream log;
  const StepRecord last = solver.run(
      scene.steps, [](const StepRecord&) {}, Verbosity::verbose, log);
  HertzRun r;
  r.converged = last.converged;
  r.log = log.str();
  r.state = contact.states()[0];
  r.balance = solver.balance();
  r.profile = pressure_profile(scene, contact.pairs()[0], r.state, *contact_scene.profiles[0]);
  r.cutbacks = last.cutbacks;
  r.iterations = static_cast<int>(last.iterations.size()) - 1;
  return r;
}

/// The text of the Hertz sample scene, for variants of it.
std::string sample_text() {
  return read_text_file(std::string(MORTISE_SAMPLES_DIR) + "/hertz/hertz.json");
}

HertzRun run(const std::string& file) {
  Scene scene = read_scene(std::string(MORTISE_SAMPLES_DIR) + "/hertz/" + file);
  return solve(scene);
}

} // namespace

TEST(Hertz, NurbsN2OnTheGradedMeshMatchesTheExactSolution) {
  const HertzRun n2 = run("hertz.json");
  ASSERT_TRUE(n2.converged) << n2.log;
  // the plane carries the load applied to the quarter model, the supports nothing along z ...
  const double load = -n2.balance.loads.z();
  EXPECT_NEAR(n2.state.force.z(), load, 1e-12 * load);
  EXPECT_NEAR(n2.balance.supports.z(), 0.0, 1e-12 * load);
  // ... which is P / 4 = pi R^2 pe / 4 up to the Gauss quadrature of the loads on the sample's
  // one rational element in azimuth (3.7e-6 relative)
  EXPECT_NEAR(load, std::numbers::pi * 1e-4 / 4, 1e-5 * std::numbers::pi * 1e-4 / 4);
  EXPECT_EQ(n2.state.n_failed, 0);
  for (int a = 0; a < n2.state.weighted_gap.size(); ++a) {
    if (n2.state.active[a]) {
      EXPECT_LT(std::abs(n2.state.weighted_gap[a]), 1e-10 * n2.size);
    }
  }
  std::cout << "Hertz N2: peak error " << n2.profile.peak_error << ", contact radius error "
            << n2.profile.radius_error << ", L2 error " << n2.profile.l2_error
            << ", min pressure / p0 " << n2.profile.min_pressure / 0.0418719 << "\n";
  EXPECT_LT(std::abs(n2.profile.peak_error), 0.03);
  EXPECT_LT(std::abs(n2.profile.radius_error), 0.05);
  EXPECT_GT(n2.profile.min_pressure, -1e-3 * 0.0418719);

  // L2 at the same contact surface resolution: runs, and is worse (the paper's Fig. 2)
  const HertzRun l2 = run("hertz_l2.json");
  ASSERT_TRUE(l2.converged) << l2.log;
  // (the loads act on the interpolated sphere, whose projected areas differ from the exact ones
  // by the interpolation error)
  EXPECT_NEAR(l2.state.force.z(), std::numbers::pi * 1e-4 / 4, 1e-3 * std::numbers::pi * 1e-4 / 4);
  std::cout << "Hertz L2: peak error " << l2.profile.peak_error << ", contact radius error "
            << l2.profile.radius_error << ", L2 error " << l2.profile.l2_error
            << ", min pressure / p0 " << l2.profile.min_pressure / 0.0418719 << "\n";
  EXPECT_GT(l2.profile.l2_error, n2.profile.l2_error);
  // no phantom contact ring where the surface is open (the open-support rule of
  // mortar_contact.hpp): the contact radius is right
  EXPECT_LT(std::abs(l2.profile.radius_error), 0.05);
  EXPECT_LT(l2.profile.min_pressure, n2.profile.min_pressure);
}

TEST(Hertz, CoarseLagrangeStartsConvergeWithoutCutbacks) {
  // The coarse graded mesh (u 20, w 6, v 3) converted to L2: its first iterate brings points
  // with small positive gaps into the active set; an open-support bound of 1% of the support
  // would let them cycle into a singular tangent.
  const std::string coarse = test::with(
      sample_text(), R"("refine": {"grade": ["u=max:48:0.75:0.053", "w=max:14:0.75:0.1"]})",
      R"("refine": {"grade": ["u=max:20:0.75:0.1", "w=max:6:0.75:0.1"], "h": ["v=3"]},
         "discretization": {"type": "lagrange", "order": 2, "matched": "outer"})");
  Scene scene =
      parse_scene(coarse, "hertz_coarse_l2.json", std::string(MORTISE_SAMPLES_DIR) + "/hertz");
  const PhaseTimes before = phase_times();
  const HertzRun l2 = solve(scene);
  ASSERT_TRUE(l2.converged) << l2.log;
  EXPECT_EQ(l2.cutbacks, 0) << l2.log;
  EXPECT_LE(l2.iterations, 5) << l2.log;
  // The active set changes from iteration to iteration (+ and - in the log), the tangent's
  // pattern does not: every entry an active set can have is in it from the start (a rigid
  // master), so the factorization's symbolic analysis runs once.
  EXPECT_NE(l2.log.find(" (+"), std::string::npos) << l2.log;
  const PhaseTimes spent = phase_times() - before;
  EXPECT_EQ(spent.calls[static_cast<int>(Phase::symbolic_factorization)], 1);
  EXPECT_EQ(spent.calls[static_cast<int>(Phase::numeric_factorization)], l2.iterations);
  EXPECT_NEAR(l2.state.force.z(), std::numbers::pi * 1e-4 / 4, 1e-2 * std::numbers::pi * 1e-4 / 4);
}

TEST(Hertz, AColdStartTakesTheDeepestPenetrationsFirstAndDoesNotOvershoot) {
  // Fine in the inclination (u = 120 graded), coarse elsewhere: taking every new penetration
  // at once overshoots by several rings of control points, which the active set then releases
  // one per iteration; the growth limit (mortar_contact.hpp) takes the deepest first.
  const std::string fine = test::with(
      sample_text(), R"("refine": {"grade": ["u=max:48:0.75:0.053", "w=max:14:0.75:0.1"]})",
      R"("refine": {"grade": ["u=max:120:0.75:0.1", "w=max:6:0.75:0.1"], "h": ["v=2"]})");
  const std::string dir = std::string(MORTISE_SAMPLES_DIR) + "/hertz";
  Scene limited_scene = parse_scene(fine, "hertz_u120.json", dir);
  const HertzRun limited = solve(limited_scene);
  Scene all_scene = parse_scene(
      test::with(fine, R"("initial_gap": 1e-3,)", R"("initial_gap": 1e-3, "growth_limit": 0,)"),
      "hertz_u120_all.json", dir);
  const HertzRun all = solve(all_scene);
  ASSERT_TRUE(limited.converged) << limited.log;
  ASSERT_TRUE(all.converged) << all.log;
  EXPECT_LE(limited.iterations, 4) << limited.log;
  EXPECT_GE(all.iterations, 6) << all.log; // (7 when measured)
  // the same answer: the converged state obeys (41) either way
  EXPECT_EQ(limited.state.active, all.state.active);
  EXPECT_NEAR(limited.state.force.z(), std::numbers::pi * 1e-4 / 4, 1e-12);
  EXPECT_LT((limited.state.multiplier - all.state.multiplier).lpNorm<Eigen::Infinity>(),
            1e-9 * all.state.multiplier.lpNorm<Eigen::Infinity>());
}

namespace {

/// The Hertz scene on the coarse graded mesh (u 20, w 6, v 3) of N4: the NURBS elevated to
/// degree 4 in every direction.
Scene coarse_n4_scene() {
  const std::string coarse = test::with(
      sample_text(), R"("refine": {"grade": ["u=max:48:0.75:0.053", "w=max:14:0.75:0.1"]})",
      R"("refine": {"grade": ["u=max:20:0.75:0.1", "w=max:6:0.75:0.1"], "h": ["v=3"],
                    "elevate": ["u=2", "v=2", "w=3"]})");
  return parse_scene(coarse, "hertz_coarse_n4.json", std::string(MORTISE_SAMPLES_DIR) + "/hertz");
}

} // namespace

TEST(Hertz, ThePolesFunctionIsSharedAmongItsRing) {
  const Scene scene = coarse_n4_scene();
  const SlaveSurface slave = slave_surface(scene.bodies[0].mesh, 0, "outer", 6);
  // the pole is one control point, with a ring of 7 (3 elements of degree 4 in azimuth)
  ASSERT_EQ(slave.pole_rings.size(), 1u);
  const auto& [pole, ring] = *slave.pole_rings.begin();
  EXPECT_NEAR(scene.bodies[0].mesh.reference_nodes(slave.nodes[pole], 2), -1.0, 1e-12);
  EXPECT_EQ(ring.size(), 7u);
  EXPECT_EQ(slave.areas[pole], 0.0);
  // On the pole's facets: the Phi sum to one, are non-negative and vanish for the pole; along
  // the edges the facets share they agree (the multiplier field is continuous there).
  auto phi_at = [&](int f, const ParametricPoint& t) {
    std::map<int, double> phi;
    const Eigen::VectorXd values = multiplier_functions(slave.facets[f], t);
    for (Eigen::Index a = 0; a < values.size(); ++a)
      phi[slave.facets[f].points[a]] += values[a];
    return phi;
  };
  std::vector<int> pole_facets;
  for (int f = 0; f < static_cast<int>(slave.facets.size()); ++f)
    if (!slave.facets[f].poles.empty())
      pole_facets.push_back(f);
  ASSERT_EQ(pole_facets.size(), 3u);
  for (const int f : pole_facets)
    for (const double s : {0.0, 0.01, 0.37, 1.0})
      for (const double t : {0.0, 0.29, 1.0}) {
        double sum = 0.0;
        for (const auto& [A, value] : phi_at(f, {s, t, 0.0})) {
          EXPECT_GE(value, -1e-14);
          if (A == pole) {
            EXPECT_EQ(value, 0.0);
          }
          sum += value;
        }
        EXPECT_NEAR(sum, 1.0, 1e-13);
      }
  // the facets' shared edges: the facets around the pole are neighbours along its row
  const int along = slave.facets[pole_facets[0]].poles[0].along;
  int shared = 0;
  for (const int f : pole_facets)
    for (const int h : pole_facets)
      for (const double s : {0.2, 0.9}) {
        ParametricPoint end{s, s, 0.0}, start{s, s, 0.0};
        end[along] = 1.0;
        start[along] = 0.0;
        const std::map<int, double> a = phi_at(f, end), b = phi_at(h, start);
        std::set<int> points_a, points_b;
        for (const auto& [A, v] : a)
          if (v > 1e-15)
            points_a.insert(A);
        for (const auto& [A, v] : b)
          if (v > 1e-15)
            points_b.insert(A);
        if (f == h || points_a != points_b)
          continue;
        ++shared;
        for (const int A : points_a)
          EXPECT_NEAR(a.at(A), b.at(A), 1e-13) << "facets " << f << ", " << h << ", point " << A;
      }
  EXPECT_EQ(shared, 4); // two shared edges, two points on each
}

TEST(Hertz, N4OnTheCoarseMeshHasNoSpikeAtThePole) {
  // A multiplier of the pole's own, fixed by a weighted gap over a sliver of area, would put
  // the peak at +36% (2.33 p0 at the pole with the shell linear through the thickness); shared
  // with its ring: -0.7%, the pole at 0.91 p0.
  Scene scene = coarse_n4_scene();
  const HertzRun n4 = solve(scene);
  ASSERT_TRUE(n4.converged) << n4.log;
  // the pole is no peak: its pressure (the first sample, r = 0) stays below the largest
  // elsewhere (before: 1.36 p0 there, the profile's maximum)
  ASSERT_EQ(n4.profile.samples.front().first, 0.0);
  double elsewhere = 0.0;
  for (const auto& [r, p] : n4.profile.samples)
    if (r > 0.0)
      elsewhere = std::max(elsewhere, p);
  EXPECT_LT(n4.profile.samples.front().second, elsewhere);
  EXPECT_LT(std::abs(n4.profile.peak_error), 0.05);
  EXPECT_NEAR(n4.state.force.z(), std::numbers::pi * 1e-4 / 4, 1e-5 * std::numbers::pi * 1e-4 / 4);
}
