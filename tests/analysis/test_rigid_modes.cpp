// The rigid-body motions that a body's prescribed dofs leave free (rigid_modes.hpp), and the
// solver's refusal of a scene without contact that has one.
#include "analysis/rigid_modes.hpp"
#include "analysis/static_solver.hpp"
#include "geometry/constructors.hpp"
#include "geometry/refinement.hpp"

#include <gtest/gtest.h>

#include <sstream>

using namespace mortise;

namespace {

/// A linear elastic block [0, 2] x [0, 1] x [0, 1], quadratic, 2 x 1 x 1 elements.
std::vector<Body> block() {
  MultiPatch model = box({0, 0, 0}, {2, 1, 1});
  for (int d = 0; d < 3; ++d)
    model.patches[0] = elevate_degree(model.patches[0], d, 1);
  model.patches[0] = refine_uniformly(model.patches[0], 0, 2);
  std::vector<Body> bodies;
  bodies.push_back({"block", discretize(model, QuadratureChoice::p_plus_1),
                    LinearElastic{LameParameters::from_young_poisson(1.0, 0.3)}});
  return bodies;
}

/// The free motions of the block with components of the given faces held.
std::vector<RigidMotion> free_with(const std::vector<Body>& bodies,
                                   const std::vector<std::pair<std::string, int>>& holds) {
  const DofMap dofs = dof_map(bodies);
  std::vector<char> constrained(dofs.n_dofs, 0);
  for (const auto& [face, component] : holds)
    for (const int node : bodies[0].mesh.boundary_nodes(face))
      constrained[dofs.dof(0, node, component)] = 1;
  return free_rigid_motions(bodies, 0, dofs, constrained);
}

} // namespace

TEST(RigidModes, ThreeSymmetryPlanesLeaveNoMotionFree) {
  EXPECT_TRUE(free_with(block(), {{"xmin", 0}, {"ymin", 1}, {"zmin", 2}}).empty());
}

TEST(RigidModes, AMissingSymmetryPlaneLeavesItsTranslationFree) {
  const std::vector<RigidMotion> free = free_with(block(), {{"ymin", 1}, {"zmin", 2}});
  ASSERT_EQ(free.size(), 1u);
  EXPECT_NEAR(free[0].translation.x(), 1.0, 1e-12);
  EXPECT_NEAR(free[0].rotation.norm(), 0.0, 1e-12);
  EXPECT_EQ(free[0].describe(), "translation along x");
}

TEST(RigidModes, AFaceHeldInOneComponentLeavesTwoTranslationsAndARotation) {
  // z held on zmin: x and y translations and the rotation about z are free (3 motions), the
  // rotations about x and y are not.
  const std::vector<RigidMotion> free = free_with(block(), {{"zmin", 2}});
  ASSERT_EQ(free.size(), 3u);
  for (const RigidMotion& m : free) {
    EXPECT_NEAR(m.translation.z(), 0.0, 1e-12);
    EXPECT_NEAR(m.rotation.x(), 0.0, 1e-12);
    EXPECT_NEAR(m.rotation.y(), 0.0, 1e-12);
  }
}

TEST(RigidModes, AFaceHeldInItsPlaneLeavesItsNormalTranslationAndTwoRotationsFree) {
  // xmin (x = 0) held in y and z: the rotation about x moves the face in its plane, restrained;
  // the x translation is free, and so are the rotations about y and z through axes in the face
  // (they move its points along x only).
  const std::vector<RigidMotion> free = free_with(block(), {{"xmin", 1}, {"xmin", 2}});
  ASSERT_EQ(free.size(), 3u);
  for (const RigidMotion& m : free) {
    EXPECT_NEAR(m.rotation.x(), 0.0, 1e-12);
    if (m.rotation.norm() > 1e-12) { // (an axis through the face x = 0)
      EXPECT_NEAR(m.axis_point.x(), 0.0, 1e-10) << m.describe();
    }
  }
}

TEST(RigidModes, ALinearSceneWithAFreeTranslationIsRefusedNamingTheBodyAndDirection) {
  // Without the check a linear solve returns an arbitrary offset along x (CHOLMOD factorizes
  // the singular stiffness without a complaint).
  const std::vector<Body> bodies = block();
  LoadCase loads;
  loads.displacements.push_back({0, bodies[0].mesh.boundary_nodes("ymin"), 1, 0.0, {}});
  loads.displacements.push_back({0, bodies[0].mesh.boundary_nodes("zmin"), 2, 0.0, {}});
  loads.face_loads.push_back({FaceLoad::Kind::pressure, 0, "zmax", 1e-3});
  StaticSolver solver(bodies, loads, NewtonSettings{});
  std::ostringstream log;
  const StepRecord step = solver.run(
      1, [](const StepRecord&) {}, Verbosity::quiet, log);
  EXPECT_FALSE(step.converged) << "a free translation was solved";
  EXPECT_TRUE(step.fatal);
  EXPECT_EQ(solver.n_solves(), 0);
  EXPECT_EQ(step.failure.find("body \"block\" can move as a rigid body (translation along x)"), 0u)
      << step.failure;
}
