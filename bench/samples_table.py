#!/usr/bin/env python3
"""The samples as shipped: runs every scene of BENCHMARKS.md's samples table once (`mortise
analyze`, the default threads), prints its row (dofs, steps, Newton iterations of every
increment, a cut-back one's included: median / max, linear solves, cutbacks, increments past a
fold, relaxation updates, the oscillation of Rz, the wall time) and plots the oscillation of the
ironing samples' Rz by discretization (bench/results/samples_oscillation.svg).

Usage: bench/samples_table.py [--mortise build/cli/mortise] [--out out/samples_table]
       [--svg bench/results/samples_oscillation.svg]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

from svg_chart import bar_chart

SCENES = ["ring/ring_l2.json", "ironing/ironing_n1_short.json", "ironing/ironing_l2_short.json",
          "ironing/ironing_n2_short.json", "ironing/ironing_n3_short.json",
          "rotating-ironing/rotating_ironing_n1_short.json",
          "rotating-ironing/rotating_ironing_l2_short.json",
          "rotating-ironing/rotating_ironing_n2_short.json",
          "rotating-ironing/rotating_ironing_n3_short.json",
          "cylinder-ironing/cylinder_ironing_n2_short.json", "hertz/hertz.json",
          "hertz/hertz_l2.json", "ring/ring_n2.json"]
OSCILLATION = [("block ironing", "ironing/ironing_%s_short.json"),
               ("rotating ironing", "rotating-ironing/rotating_ironing_%s_short.json")]
DISCRETIZATIONS = ["n1", "l2", "n2", "n3"]


def rz_oscillation(summary):
    for group in summary.get("oscillation", {}).values():
        if "Rz" in group:
            return group["Rz"]
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mortise", default="build/cli/mortise")
    parser.add_argument("--out", default="out/samples_table")
    parser.add_argument("--svg", default="bench/results/samples_oscillation.svg")
    args = parser.parse_args()
    samples = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "samples")
    print("| scene | dofs | steps | Newton iterations a step (median / max) | linear solves | "
          "cutbacks | increments past a fold | relaxation updates | oscillation of Rz | seconds |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    oscillation, failed = {}, 0
    for scene in SCENES:
        out = os.path.join(args.out, scene.replace("/", "_").replace(".json", ""))
        start = time.monotonic()
        run = subprocess.run([args.mortise, "analyze", os.path.join(samples, scene), "-q", "-o", out],
                             capture_output=True, text=True)
        seconds = time.monotonic() - start
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        if run.returncode != 0 or summary["status"] != "converged":
            failed += 1
            print("| `%s` | failed: %s |" % (scene, run.stderr.strip()[-100:]), flush=True)
            continue
        steps = summary["steps"]
        iterations = [n for s in steps for n in s.get("substep_iterations", [s["iterations"]])]
        rz = rz_oscillation(summary)
        oscillation[scene] = rz
        print("| `%s` | %d | %d | %g / %d | %d | %d | %d | %d | %s | %.1f |" % (
            scene, summary["dofs"], len(steps), statistics.median(iterations), max(iterations),
            summary["linear_solves"], sum(s["cutbacks"] for s in steps),
            sum(s.get("arc_increments", 0) for s in steps),
            sum(s.get("relaxation_iterations", 0) for s in steps),
            "" if rz is None else "%.2f%%" % (100 * rz), seconds), flush=True)
    values = [[None if oscillation.get(pattern % d) is None else 100 * oscillation[pattern % d]
               for _, pattern in OSCILLATION] for d in DISCRETIZATIONS]
    bar_chart(args.svg, [name for name, _ in OSCILLATION], [d.upper() for d in DISCRETIZATIONS],
              values, "oscillation of Rz [%]")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
