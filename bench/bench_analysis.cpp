// Analysis benchmarks: assembly time per element and per dof (NURBS and Lagrange, p = 1..4, p+1
// and 2p Gauss points), factorization and solve times with CHOLMOD and UMFPACK (10^4 to 10^5
// dofs), the pattern and assembly of a 31 944-dof cube, and the OpenMP speed-up of the assembly.
// Results and the command line go in BENCHMARKS.md.
//
//   build/bench/bench_analysis --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include "analysis/assembly.hpp"
#include "analysis/linear_solver.hpp"
#include "geometry/constructors.hpp"
#include "geometry/refinement.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

using namespace mortise;

namespace {

const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);

/// A unit cube of n^3 elements of degree p: NURBS (k-refined, C^{p-1}) or Lagrange of order p.
std::vector<Body> cube(int p, int n, bool nurbs, QuadratureChoice rule) {
  MultiPatch block = box({0, 0, 0}, {1, 1, 1});
  for (int d = 0; d < 3; ++d)
    block.patches[0] = refine(block.patches[0], d, nurbs ? p - 1 : 0,
                              uniform_split_knots(block.patches[0].knot_vector(d), n));
  std::vector<Body> bodies;
  if (nurbs)
    bodies.push_back({"cube", discretize(block, rule), NeoHookean{lame}});
  else
    bodies.push_back(
        {"cube", discretize(to_lagrange(block, {p, NodePlacement::equispaced, false, ""}), rule),
         NeoHookean{lame}});
  return bodies;
}

void assembly(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0));
  const bool nurbs = state.range(1) == 1;
  const QuadratureChoice rule =
      state.range(2) == 0 ? QuadratureChoice::p_plus_1 : QuadratureChoice::two_p;
  const int n = 12 / p + 2;
  const std::vector<Body> bodies = cube(p, n, nurbs, rule);
  SystemAssembler assembler(bodies);
  Eigen::VectorXd u = Eigen::VectorXd::Constant(assembler.dofs().n_dofs, 1e-3), R;
  for (auto _ : state) {
    assembler.assemble(u, R, true);
    benchmark::DoNotOptimize(R.data());
  }
  const double elements = static_cast<double>(bodies[0].mesh.elements.size());
  state.counters["elements"] = elements;
  state.counters["dofs"] = assembler.dofs().n_dofs;
  // seconds per element and per dof (kInvert of a rate)
  state.counters["per_element"] = benchmark::Counter(
      elements, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["per_dof"] =
      benchmark::Counter(assembler.dofs().n_dofs, benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
}

void factorize_and_solve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const LinearSolverKind kind =
      state.range(1) == 0 ? LinearSolverKind::cholesky : LinearSolverKind::lu;
  const std::vector<Body> bodies = cube(1, n, true, QuadratureChoice::p_plus_1);
  SystemAssembler assembler(bodies);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(assembler.dofs().n_dofs), R;
  assembler.assemble(u, R, true);
  // clamp the x = 0 face so that K is positive definite
  std::vector<char> fixed(assembler.dofs().n_dofs, 0);
  for (const int node : bodies[0].mesh.boundary_nodes("xmin"))
    for (int i = 0; i < 3; ++i)
      fixed[assembler.dofs().dof(0, node, i)] = 1;
  eliminate_dofs(assembler.tangent(), fixed);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(assembler.dofs().n_dofs);
  std::unique_ptr<LinearSolver> solver = make_linear_solver(kind);
  solver->factorize(assembler.tangent()); // symbolic analysis once, outside the timing
  for (auto _ : state) {
    solver->factorize(assembler.tangent());
    const Eigen::VectorXd x = solver->solve(b);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["dofs"] = assembler.dofs().n_dofs;
  state.SetLabel(solver->name());
}

void assembly_threads(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const std::vector<Body> bodies = cube(2, 10, true, QuadratureChoice::two_p);
  SystemAssembler assembler(bodies);
  Eigen::VectorXd u = Eigen::VectorXd::Constant(assembler.dofs().n_dofs, 1e-3), R;
  for (auto _ : state) {
    assembler.assemble(u, R, true);
    benchmark::DoNotOptimize(R.data());
  }
  omp_set_num_threads(omp_get_num_procs());
}

/// The issue 11 cubes: NURBS of degree p = 2 or 3, C^{p-1}, with c^3 control points (c = 22:
/// 31 944 dofs, c = 31: 89 373 dofs), linear elastic, p+1 Gauss points.
std::vector<Body> large_cube(int p, int c) {
  const int n = c - p;
  std::vector<Body> bodies = cube(p, n, true, QuadratureChoice::p_plus_1);
  bodies[0].material = LinearElastic{lame};
  return bodies;
}

void discretize_large(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        large_cube(p, static_cast<int>(state.range(1)))[0].mesh.elements.data());
}

void pattern_large(benchmark::State& state) {
  const std::vector<Body> bodies =
      large_cube(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    SystemAssembler assembler(bodies);
    benchmark::DoNotOptimize(assembler.tangent().valuePtr());
  }
  state.counters["dofs"] = SystemAssembler(bodies).dofs().n_dofs;
}

void assembly_large(benchmark::State& state) {
  const std::vector<Body> bodies =
      large_cube(static_cast<int>(state.range(0)), static_cast<int>(state.range(2)));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  SystemAssembler assembler(bodies);
  Eigen::VectorXd u = Eigen::VectorXd::Constant(assembler.dofs().n_dofs, 1e-3), R;
  for (auto _ : state) {
    assembler.assemble(u, R, true);
    benchmark::DoNotOptimize(R.data());
  }
  omp_set_num_threads(omp_get_num_procs());
  state.counters["dofs"] = assembler.dofs().n_dofs;
}

} // namespace

// (p, c): the discretization (refinement, elements and their quadrature data), the pattern (the
// assembler's construction) and the assembly (p, threads, c) of 31 944 (c = 22) and 89 373
// (c = 31) dofs
BENCHMARK(discretize_large)
    ->ArgsProduct({{2, 3}, {22, 31}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(pattern_large)
    ->ArgsProduct({{2, 3}, {22, 31}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(assembly_large)
    ->ArgsProduct({{2, 3}, {1, 2}, {22, 31}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// (p, nurbs?, rule: 0 = p+1, 1 = 2p)
BENCHMARK(assembly)
    ->ArgsProduct({{1, 2, 3, 4}, {1, 0}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// (elements per direction, solver: 0 = CHOLMOD, 1 = UMFPACK): N1 cubes of 1.0e4, 3.2e4, 9.8e4 dofs
BENCHMARK(factorize_and_solve)
    ->ArgsProduct({{14, 21, 31}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(assembly_threads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
