#!/usr/bin/env python3
"""The Hertz ladder: run time against error at rising refinement.

From samples/hertz/hertz.json it derives, for every level (u, w) of the sample's grading (75% of
the u elements within 5.3% of the parametric length next to the contact point, 75% of the w
elements in the outer 10% of the thickness, one element in azimuth) and every discretization:
  N2  the sample's NURBS (degree 2 in u and v, linear through the thickness)
  N3  "elevate": ["u=1", "v=1"]
  L1  Lagrange elements of order 1 converted from the N2 refinement with u / 12 elements in
      azimuth, "matched": "outer" (about as many nodes along the contact surface as that N2 has
      control points): the NURBS octant is exact with one element in azimuth, the facets of L1
      are not
runs `mortise analyze` REPETITIONS times, and prints a Markdown table (dofs, Newton iterations,
the median wall time of the whole run, the errors against the Hertz solution at the reference
radius) and writes a log-log plot of the L2 error of the pressure against the wall time as SVG.

Usage: bench/hertz_ladder.py [--mortise build/cli/mortise] [--out out/hertz_ladder]
       [--repetitions 3] [--svg bench/results/hertz_ladder.svg]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

from svg_chart import line_chart

LEVELS = [(12, 4), (24, 7), (48, 14), (96, 28)]
VARIANTS = ["N2", "N3", "L1"]


def scene_for(sample, sample_dir, variant, u, w):
    scene = json.loads(json.dumps(sample))
    body = scene["bodies"][0]
    body["geometry"] = os.path.normpath(os.path.join(sample_dir, body["geometry"]))
    body["refine"] = {"grade": ["u=max:%d:0.75:0.053" % u, "w=max:%d:0.75:0.1" % w]}
    if variant == "N3":
        body["refine"]["elevate"] = ["u=1", "v=1"]
    if variant == "L1":
        body["refine"]["h"] = ["v=%d" % max(1, u // 12)]
        body["discretization"] = {"type": "lagrange", "order": 1, "matched": "outer"}
    scene["description"] = "%s, u %d, w %d: the Hertz ladder (bench/hertz_ladder.py)" % (variant, u, w)
    return scene


def svg_plot(rows, path):
    """A log-log plot of the L2 error (%) against the wall time (s), one line per variant."""
    series = [(variant, sorted((r["seconds"], 100 * r["l2_error"]) for r in rows
                               if r["variant"] == variant)) for variant in VARIANTS]
    line_chart(path, [(name, points) for name, points in series if points],
               "wall time of the whole run [s]", "L2 error of the pressure [%]", log_x=True,
               log_y=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mortise", default="build/cli/mortise")
    parser.add_argument("--out", default="out/hertz_ladder")
    parser.add_argument("--repetitions", type=int, default=3)
    parser.add_argument("--svg", default="bench/results/hertz_ladder.svg")
    args = parser.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    sample_path = os.path.join(root, "samples", "hertz", "hertz.json")
    with open(sample_path) as f:
        sample = json.load(f)
    os.makedirs(args.out, exist_ok=True)
    rows = []
    print("| discretization | u | w | dofs | Newton iterations | seconds (median of %d) | peak error | radius error | L2 error |" % args.repetitions)
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for u, w in LEVELS:
        for variant in VARIANTS:
            name = "%s_u%d_w%d" % (variant, u, w)
            scene_path = os.path.join(args.out, name + ".json")
            with open(scene_path, "w") as f:
                json.dump(scene_for(sample, os.path.dirname(sample_path), variant, u, w), f, indent=1)
            seconds = []
            for _ in range(args.repetitions):
                start = time.monotonic()
                run = subprocess.run([args.mortise, "analyze", scene_path, "-q", "-o", os.path.join(args.out, name)],
                                     capture_output=True, text=True)
                seconds.append(time.monotonic() - start)
            with open(os.path.join(args.out, name, "summary.json")) as f:
                summary = json.load(f)
            if run.returncode != 0 or summary["status"] != "converged":
                print("| %s | %d | %d | %d | failed: %s | | | | |" % (variant, u, w, summary.get("dofs", 0), run.stderr.strip()[-80:]))
                continue
            hertz = summary["contact"][0]["profile"]["hertz"]
            row = {"variant": variant, "u": u, "w": w, "dofs": summary["dofs"],
                   "iterations": summary["steps"][0]["iterations"], "seconds": statistics.median(seconds),
                   "peak_error": hertz["peak_error"], "radius_error": hertz["radius_error"],
                   "l2_error": hertz["l2_error"]}
            rows.append(row)
            print("| %s | %d | %d | %d | %d | %.2f | %+.2f%% | %+.2f%% | %.2f%% |" % (
                variant, u, w, row["dofs"], row["iterations"], row["seconds"], 100 * row["peak_error"],
                100 * row["radius_error"], 100 * row["l2_error"]), flush=True)
    if rows:
        svg_plot(rows, args.svg)
        with open(os.path.join(args.out, "ladder.json"), "w") as f:
            json.dump(rows, f, indent=1)
    return 0 if len(rows) == len(LEVELS) * len(VARIANTS) else 1


if __name__ == "__main__":
    sys.exit(main())
