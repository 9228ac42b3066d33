#!/usr/bin/env python3
"""The geometry and analysis kernels' plots, from the JSON that Google Benchmark writes
(`--benchmark_out=FILE --benchmark_out_format=json`, with or without aggregates: the medians are
taken when present):

  bench/results/geometry_kernel.svg   points a second of the basis (values and gradients) and of
                                      the map against the degree (bench_geometry)
  bench/results/analysis_assembly.svg the neo-Hookean assembly's time per element against the
                                      degree, NURBS and Lagrange, p + 1 and 2p Gauss points
                                      (bench_analysis, the `assembly/` benchmarks)

Usage: bench/kernel_plots.py [--geometry out/bench_geometry.json]
       [--analysis out/bench_analysis.json] [--svg bench/results]
"""
import argparse
import json
import os
import sys

from svg_chart import line_chart


def medians(path):
    """name -> the benchmark's entry (its median if aggregated)."""
    with open(path) as f:
        runs = json.load(f)["benchmarks"]
    found = {}
    for run in runs:
        name = run.get("run_name", run["name"])
        if run.get("run_type") == "aggregate" and run.get("aggregate_name") != "median":
            continue
        if run.get("run_type") == "aggregate" or name not in found:
            found[name] = run
    return found


def geometry_plot(path, svg):
    runs = medians(path)
    series = []
    for name, label in [("basis_values_and_gradients", "basis values and gradients"),
                        ("point_evaluation", "a point of the map")]:
        points = [(p, runs["%s/%d" % (name, p)]["items_per_second"] / 1e6) for p in range(1, 5)
                  if "%s/%d" % (name, p) in runs]
        if points:
            series.append((label, points))
    if not series:
        sys.exit("kernel_plots.py: no point benchmarks in " + path)
    line_chart(os.path.join(svg, "geometry_kernel.svg"), series, "degree p",
               "million points a second")


def analysis_plot(path, svg):
    runs = medians(path)
    series = []
    for nurbs, family in [(1, "NURBS"), (0, "Lagrange")]:
        for rule, points_name in [(0, "p + 1"), (1, "2p")]:
            points = []
            for p in range(1, 5):
                run = runs.get("assembly/%d/%d/%d/real_time" % (p, nurbs, rule))
                if run:
                    points.append((p, 1e6 * run["per_element"]))
            if points:
                series.append(("%s, %s points" % (family, points_name), points))
    if not series:
        sys.exit("kernel_plots.py: no assembly/ benchmarks in " + path)
    line_chart(os.path.join(svg, "analysis_assembly.svg"), series, "degree p",
               "assembly time per element [us]", log_y=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--geometry")
    parser.add_argument("--analysis")
    parser.add_argument("--svg", default="bench/results")
    args = parser.parse_args()
    if args.geometry:
        geometry_plot(args.geometry, args.svg)
    if args.analysis:
        analysis_plot(args.analysis, args.svg)


if __name__ == "__main__":
    main()
