#!/usr/bin/env python3
"""The Hertz ladder (issue 11): run time against error at rising refinement.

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
import math
import os
import statistics
import subprocess
import sys
import time

LEVELS = [(12, 4), (24, 7), (48, 14), (96, 28)]
VARIANTS = ["N2", "N3", "L1"]
COLOURS = {"N2": "#1f77b4", "N3": "#2ca02c", "L1": "#d62728"}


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
    width, height, left, right, top, bottom = 640, 420, 70, 110, 20, 50
    times = [r["seconds"] for r in rows]
    errors = [100 * r["l2_error"] for r in rows]
    def decades(values):
        return math.floor(math.log10(min(values))), math.ceil(math.log10(max(values)))
    t0, t1 = decades(times)
    e0, e1 = decades(errors)
    def x(t):
        return left + (math.log10(t) - t0) / (t1 - t0) * (width - left - right)
    def y(e):
        return height - bottom - (math.log10(e) - e0) / (e1 - e0) * (height - top - bottom)
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (width, height),
           '<rect width="100%" height="100%" fill="white"/>']
    for d in range(t0, t1 + 1):
        out.append('<line x1="%.1f" y1="%d" x2="%.1f" y2="%d" stroke="#ddd"/>' % (x(10 ** d), top, x(10 ** d), height - bottom))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%g</text>' % (x(10 ** d), height - bottom + 16, 10 ** d))
    for d in range(e0, e1 + 1):
        out.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (left, y(10 ** d), width - right, y(10 ** d)))
        out.append('<text x="%d" y="%.1f" text-anchor="end">%g%%</text>' % (left - 6, y(10 ** d) + 4, 10 ** d))
    out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="black"/>' % (left, top, width - left - right, height - top - bottom))
    out.append('<text x="%d" y="%d" text-anchor="middle">wall time of the whole run [s]</text>' % ((left + width - right) // 2, height - 12))
    out.append('<text transform="translate(16,%d) rotate(-90)" text-anchor="middle">L2 error of the pressure</text>' % ((top + height - bottom) // 2))
    for k, variant in enumerate(VARIANTS):
        points = sorted((r["seconds"], 100 * r["l2_error"]) for r in rows if r["variant"] == variant)
        if not points:
            continue
        colour = COLOURS[variant]
        out.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>' % (
            colour, " ".join("%.1f,%.1f" % (x(t), y(e)) for t, e in points)))
        for t, e in points:
            out.append('<circle cx="%.1f" cy="%.1f" r="3.5" fill="%s"/>' % (x(t), y(e), colour))
        ly = top + 20 + 20 * k
        out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="%s" stroke-width="2"/>' % (width - right + 12, ly, width - right + 36, ly, colour))
        out.append('<text x="%d" y="%d">%s</text>' % (width - right + 42, ly + 4, variant))
    out.append('</svg>')
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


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
