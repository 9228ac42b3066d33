#include "analysis/assembly.hpp"
#include "analysis/boundary_conditions.hpp"
#include "analysis/discretization.hpp"
#include "geometry/constructors.hpp"
#include "geometry/refinement.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <map>
#include <omp.h>
#include <random>
#include <set>

using namespace mortise;

namespace {

std::vector<Body> two_bodies() {
  const LameParameters lame = LameParameters::from_young_poisson(2.0, 0.3);
  MultiPatch ring = cylindrical_shell_sector({0, 0, 0}, 0.5, {0.1, 0.1}, 1.5, 0.4);
  for (NurbsPatch& p : ring.patches)
    p = refine_uniformly(elevate_degree(p, 2, 1), 0, 3);
  MultiPatch block = box({0, 0, -1}, {1, 1, 0.5});
  std::vector<Body> bodies;
  bodies.push_back({"ring", discretize(ring, QuadratureChoice::two_p), NeoHookean{lame}});
  bodies.push_back({"block",
                    discretize(to_lagrange(block, {2, NodePlacement::gauss_lobatto, false, ""}),
                               QuadratureChoice::p_plus_1),
                    LinearElastic{lame}});
  return bodies;
}

// The two bodies and a quadratic NURBS cube of 12^3 elements: enough elements for groups of
// several consecutive elements in the parallel scatter.
std::vector<Body> three_bodies() {
  std::vector<Body> bodies = two_bodies();
  MultiPatch cube = box({2, 0, 0}, {1, 1, 1});
  for (NurbsPatch& p : cube.patches)
    for (int d = 0; d < 3; ++d)
      p = refine_uniformly(elevate_degree(p, d, 1), d, 12);
  bodies.push_back({"cube", discretize(cube, QuadratureChoice::p_plus_1),
                    NeoHookean{LameParameters::from_young_poisson(1.0, 0.3)}});
  return bodies;
}

Eigen::VectorXd random_displacement(int n, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd u(n);
  for (int i = 0; i < n; ++i)
    u[i] = amplitude * unit(rng);
  return u;
}

} // namespace

TEST(Assembly, AssembledTangentMatchesCentralDifferences) {
  const std::vector<Body> bodies = two_bodies();
  SystemAssembler assembler(bodies);
  const int n = assembler.dofs().n_dofs;
  const Eigen::VectorXd u = random_displacement(n, 0.01, 1);
  Eigen::VectorXd R;
  ASSERT_TRUE(assembler.assemble(u, R, true).valid);
  const Eigen::MatrixXd K = Eigen::MatrixXd(assembler.tangent());
  const double h = 1e-7;
  Eigen::MatrixXd fd(n, n);
  SystemAssembler probe(bodies);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd up = u, um = u, Rp, Rm;
    up[j] += h;
    um[j] -= h;
    probe.assemble(up, Rp, false);
    probe.assemble(um, Rm, false);
    fd.col(j) = (Rp - Rm) / (2 * h);
  }
  EXPECT_LT((fd - K).norm(), test::finite_difference * K.norm());
}

TEST(Assembly, ResultsDoNotDependOnTheThreadCount) {
  const std::vector<Body> bodies = three_bodies();
  SystemAssembler assembler(bodies);
  const Eigen::VectorXd u = random_displacement(assembler.dofs().n_dofs, 0.01, 2);
  Eigen::VectorXd R1, R2;
  omp_set_num_threads(1);
  assembler.assemble(u, R1, true);
  const SparseMatrix K1 = assembler.tangent();
  omp_set_num_threads(2);
  assembler.assemble(u, R2, true);
  const SparseMatrix K2 = assembler.tangent();
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ((R1 - R2).cwiseAbs().maxCoeff(), 0.0); // the same sums in the same order
  EXPECT_EQ((K1 - K2).cwiseAbs().sum(), 0.0);
}

TEST(Assembly, ThePatternHoldsEveryPairOfDofsOfAnElementAndNothingElse) {
  const std::vector<Body> bodies = two_bodies();
  SystemAssembler assembler(bodies);
  const DofMap& dofs = assembler.dofs();
  std::set<std::pair<int, int>> expected;
  for (int b = 0; b < 2; ++b)
    for (const ElementGeometry& element : bodies[b].mesh.elements)
      for (const int c : element.nodes)
        for (const int a : element.nodes)
          for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i)
              expected.emplace(dofs.dof(b, a, i), dofs.dof(b, c, j));
  std::set<std::pair<int, int>> pattern;
  const SparseMatrix& K = assembler.tangent();
  for (int c = 0; c < K.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(K, c); it; ++it)
      pattern.emplace(static_cast<int>(it.row()), c);
    const int* rows = K.innerIndexPtr() + K.outerIndexPtr()[c];
    EXPECT_TRUE(std::is_sorted(rows, K.innerIndexPtr() + K.outerIndexPtr()[c + 1]));
  }
  EXPECT_EQ(pattern, expected);
}

TEST(Assembly, NoTwoElementGroupsOfAColourShareANode) {
  const std::vector<Body> bodies = three_bodies();
  SystemAssembler assembler(bodies);
  for (int b = 0; b < 3; ++b) {
    std::vector<int> seen(bodies[b].mesh.elements.size(), 0);
    for (const auto& colour : assembler.colours(b)) {
      std::map<int, int> group_of_node;
      for (std::size_t k = 0; k < colour.size(); ++k)
        for (int e = colour[k].first; e < colour[k].last; ++e) {
          ++seen[e];
          for (const int a : bodies[b].mesh.elements[e].nodes) {
            const auto [it, inserted] = group_of_node.emplace(a, static_cast<int>(k));
            EXPECT_TRUE(inserted || it->second == static_cast<int>(k))
                << "body " << b << ", element " << e;
          }
        }
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size()));
    if (seen.size() > 1) { // (the ring's elements share nodes: more than one colour)
      EXPECT_GT(assembler.colours(b).size(), 1u);
    }
    if (b == 2) { // 1728 elements: groups of 6
      EXPECT_EQ(assembler.colours(b)[0][0].last - assembler.colours(b)[0][0].first, 6);
    }
  }
}

TEST(Assembly, StiffnessNullSpaceHoldsTheSixRigidModes) {
  const std::vector<Body> bodies = two_bodies();
  SystemAssembler assembler(bodies);
  const DofMap& dofs = assembler.dofs();
  Eigen::VectorXd R;
  assembler.assemble(Eigen::VectorXd::Zero(dofs.n_dofs), R, true);
  const SparseMatrix& K = assembler.tangent();
  const double scale = Eigen::MatrixXd(K).norm();
  for (int body = 0; body < 2; ++body)
    for (int mode = 0; mode < 6; ++mode) {
      Eigen::VectorXd v = Eigen::VectorXd::Zero(dofs.n_dofs);
      for (int a = 0; a < bodies[body].mesh.n_nodes(); ++a) {
        const Eigen::Vector3d X = bodies[body].mesh.reference_nodes.row(a);
        const Eigen::Vector3d m =
            mode < 3 ? Eigen::Vector3d::Unit(mode) : Eigen::Vector3d::Unit(mode - 3).cross(X);
        for (int i = 0; i < 3; ++i)
          v[dofs.dof(body, a, i)] = m[i];
      }
      EXPECT_LT((K * v).norm(), 1e-12 * scale * v.norm()) << "body " << body << " mode " << mode;
    }
  // ... and nothing else: K restricted to one body has exactly six zero eigenvalues.
  const int n0 = 3 * bodies[0].mesh.n_nodes();
  const Eigen::MatrixXd K0 = Eigen::MatrixXd(K).topLeftCorner(n0, n0);
  const Eigen::VectorXd eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K0).eigenvalues();
  EXPECT_LT(std::abs(eigenvalues[5]), 1e-10 * eigenvalues[n0 - 1]);
  EXPECT_GT(eigenvalues[6], 1e-6 * eigenvalues[n0 - 1]);
}

TEST(Assembly, FollowerPressureTangentMatchesCentralDifferences) {
  MultiPatch block = box({0, 0, 0}, {1, 1, 1});
  for (int d = 0; d < 3; ++d)
    block.patches[0] = refine_uniformly(elevate_degree(block.patches[0], d, 1), d, 2);
  std::vector<Body> bodies;
  bodies.push_back({"block", discretize(block, QuadratureChoice::two_p),
                    NeoHookean{LameParameters::from_young_poisson(1.0, 0.3)}});
  LoadCase loads;
  FaceLoad pressure;
  pressure.face = "zmax";
  pressure.magnitude = 0.2;
  pressure.follower = true;
  loads.face_loads.push_back(pressure);
  SystemAssembler assembler(bodies);
  const int n = assembler.dofs().n_dofs;
  const Eigen::VectorXd u = random_displacement(n, 0.05, 3);
  auto residual = [&](const Eigen::VectorXd& v, SystemAssembler& a, bool with_tangent) {
    Eigen::VectorXd R, f = Eigen::VectorXd::Zero(n);
    a.assemble(v, R, with_tangent);
    add_follower_loads(bodies, a.dofs(), loads, 1.0, v, f, with_tangent ? &a : nullptr);
    return Eigen::VectorXd(R - f);
  };
  residual(u, assembler, true);
  const Eigen::MatrixXd K = Eigen::MatrixXd(assembler.tangent());
  SystemAssembler probe(bodies);
  Eigen::MatrixXd fd(n, n);
  const double h = 1e-7;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd up = u, um = u;
    up[j] += h;
    um[j] -= h;
    fd.col(j) = (residual(up, probe, false) - residual(um, probe, false)) / (2 * h);
  }
  EXPECT_LT((fd - K).norm(), test::finite_difference * K.norm());
  // the load stiffness is not symmetric: the tangent with it differs from its transpose
  EXPECT_GT((K - K.transpose()).norm(), 1e-6 * K.norm());
}

TEST(Assembly, TheMemoryEstimateBoundsTheDiscretizationAndTangentFromAbove) {
  // estimated_bytes, which the scene reader checks before it discretizes, against what the
  // discretization and the assembled tangent of the same models hold
  MultiPatch ring = cylindrical_shell_sector({0, 0, 0}, 0.5, {0.1, 0.1}, 1.5, 0.4);
  for (NurbsPatch& p : ring.patches)
    p = refine_uniformly(refine_uniformly(elevate_degree(p, 2, 1), 0, 6), 1, 4);
  const LameParameters lame = LameParameters::from_young_poisson(2.0, 0.3);
  for (const int order : {0, 1, 2}) {
    std::vector<Body> bodies;
    const QuadratureChoice choice = QuadratureChoice::two_p;
    bodies.push_back(
        {"ring",
         order == 0
             ? discretize(ring, choice)
             : discretize(to_lagrange(ring, {order, NodePlacement::equispaced, false, ""}), choice),
         NeoHookean{lame}});
    double held = 0.0;
    for (const ElementGeometry& e : bodies[0].mesh.elements) {
      held += 8.0 * (e.values.size() + e.weights.size() + e.points.size());
      held += 8.0 * e.gradients.size();
      held += 2.0 * e.nodes.size() * e.nodes.size(); // the assembler's ranks of node pairs
    }
    SystemAssembler assembler(bodies);
    held += 12.0 * assembler.tangent().nonZeros();
    const double estimate = estimated_bytes(ring, choice, order);
    EXPECT_GE(estimate, held) << "order " << order;
    EXPECT_LE(estimate, 2.5 * held) << "order " << order;
  }
}
