// Contact between two Lagrange bodies through a scene: the die of the cylinder ironing example
// (benchmarks.md sect. 5) pressed into its slab, both L2; the master is projected on facet by
// facet across its C0 edges.
#include "analysis/io/scene_file.hpp"
#include "analysis/static_solver.hpp"
#include "contact/io/contact_scene.hpp"

#include <gtest/gtest.h>

#include <sstream>

using namespace mortise;

TEST(LagrangeContact, L2DieIndentsAnL2Slab) {
  const std::string text = R"({
 "mortise_scene": 1,
 "bodies": [
  {"name": "die", "geometry": "geometry/die.json", "refine": {"elevate": ["w=1"], "h": ["u=8", "w=2"]},
   "discretization": {"type": "lagrange", "order": 2, "matched": "outer"},
   "material": {"model": "neo_hookean", "E": 100, "nu": 0.3}},
  {"name": "slab", "geometry": "geometry/die_slab.json",
   "refine": {"elevate": ["u=1", "v=1"], "h": ["u=10", "v=4", "w=2"]},
   "discretization": {"type": "lagrange", "order": 2, "matched": "zmax"},
   "material": {"model": "neo_hookean", "E": 1, "nu": 0.3}}
 ],
 "boundary_conditions": [
  {"body": "slab", "face": "zmin", "fix": ["x", "y", "z"]},
  {"body": "die", "face": "end_start", "displacement": {"x": 0, "y": 0, "z": -0.1}},
  {"body": "die", "face": "end_stop", "displacement": {"x": 0, "y": 0, "z": -0.1}}
 ],
 "contact": [{"name": "die-slab", "slave": {"body": "die", "face": "outer"},
              "master": {"body": "slab", "face": "zmax"}}],
 "steps": 4
})";
  Scene scene = parse_scene(text, "die.json", MORTISE_SAMPLES_DIR);
  ContactScene contact_scene = read_contact(scene);
  ASSERT_FALSE(contact_scene.pairs[0].master.facets.empty());
  StaticSolver solver(scene.bodies, scene.loads, scene.newton, scene.linear_solver);
  MortarContact contact(std::move(contact_scene.pairs), solver.dofs());
  solver.add_contribution(contact);
  std::ostringstream log;
  std::vector<StepRecord> steps;
  const StepRecord last = solver.run(
      scene.steps, [&](const StepRecord& r) { steps.push_back(r); }, Verbosity::verbose, log);
  ASSERT_TRUE(last.converged) << log.str();
  for (const StepRecord& r : steps) {
    EXPECT_EQ(r.cutbacks, 0) << log.str();
    EXPECT_LE(r.iterations.size(), 9u) << log.str();
  }
  const ContactState& s = contact.states()[0];
  EXPECT_GT(s.n_active, 0);
  EXPECT_EQ(s.n_failed, 0);
  // the slab carries the die's push: its fixed face's reaction equals the contact force
  const Eigen::Vector3d reaction = solver.face_reaction(1, "zmin");
  EXPECT_GT(s.force.z(), 0.0);
  EXPECT_NEAR(reaction.z(), s.force.z(), 1e-9 * s.force.z());
}
