// Geometry kernel benchmarks: basis evaluation (points per second) and refinement of a volume patch
// to about 10^6 control points, degrees 1..4. Results and the command line go in BENCHMARKS.md.
//
//   build/bench/bench_geometry --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include "geometry/constructors.hpp"
#include "geometry/refinement.hpp"

#include <benchmark/benchmark.h>

#include <random>

using namespace mortise;

namespace {

/// The Hertz shell (rational) elevated to degree p in u and v and split into 8 x 8 x 4 elements.
NurbsPatch shell_of_degree(int p) {
  NurbsPatch patch = spherical_shell_octant({0, 0, 0}, 0.8, 1.0).patches[0];
  for (int d = 0; d < 3; ++d) {
    const int t = std::max(0, p - patch.degree(d));
    patch = refine(patch, d, t, uniform_split_knots(patch.knot_vector(d), d == 2 ? 4 : 8));
  }
  return patch;
}

void basis_values_and_gradients(benchmark::State& state) {
  const NurbsPatch patch = shell_of_degree(static_cast<int>(state.range(0)));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ParametricPoint> points(4096);
  for (ParametricPoint& xi : points)
    xi = {unit(rng), unit(rng), unit(rng)};
  NurbsBasisValues values;
  std::size_t q = 0;
  for (auto _ : state) {
    nurbs_basis(patch, points[q++ % points.size()], 1, values);
    benchmark::DoNotOptimize(values.first.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["functions"] = static_cast<double>(values.values.size());
}

void point_evaluation(benchmark::State& state) {
  const NurbsPatch patch = shell_of_degree(static_cast<int>(state.range(0)));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (auto _ : state) {
    const Eigen::Vector3d x = evaluate(patch, {unit(rng), unit(rng), unit(rng)});
    benchmark::DoNotOptimize(x.data());
  }
  state.SetItemsProcessed(state.iterations());
}

/// k-refinement of a one-element degree-1 box to degree p with (100 - p) elements per direction:
/// (100)^3 = 10^6 control points.
void k_refinement_to_a_million_control_points(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0));
  const NurbsPatch patch = box({0, 0, 0}, {1, 1, 1}).patches[0];
  const int n_elements = 100 - p;
  int n = 0;
  for (auto _ : state) {
    NurbsPatch refined = patch;
    for (int d = 0; d < 3; ++d)
      refined = refine(refined, d, p - 1, uniform_split_knots(refined.knot_vector(d), n_elements));
    n = refined.n_control_points();
    benchmark::DoNotOptimize(refined.control_points().data());
  }
  state.counters["control_points"] = n;
}

/// Order elevation by 1 in every direction (A5.9) of a degree-p patch with (99 - p) / 2 elements
/// per direction: every knot gains one multiplicity, so the result has about 10^6 control points.
void elevation_of_a_million_control_points(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0));
  NurbsPatch patch = box({0, 0, 0}, {1, 1, 1}).patches[0];
  const int n_elements = (99 - p) / 2;
  for (int d = 0; d < 3; ++d)
    patch = refine(patch, d, p - 1, uniform_split_knots(patch.knot_vector(d), n_elements));
  int n = 0;
  for (auto _ : state) {
    NurbsPatch elevated = patch;
    for (int d = 0; d < 3; ++d)
      elevated = elevate_degree(elevated, d, 1);
    n = elevated.n_control_points();
    benchmark::DoNotOptimize(elevated.control_points().data());
  }
  state.counters["control_points_before"] = patch.n_control_points();
  state.counters["control_points_after"] = n;
}

} // namespace

BENCHMARK(basis_values_and_gradients)->DenseRange(1, 4);
BENCHMARK(point_evaluation)->DenseRange(1, 4);
BENCHMARK(k_refinement_to_a_million_control_points)
    ->DenseRange(1, 4)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(elevation_of_a_million_control_points)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
