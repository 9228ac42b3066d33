#!/usr/bin/env python3
"""The ironing examples with the paper's four discretizations (benchmarks.md sect. 3-5).

From one N2 scene (degree 2 in the surface directions through "elevate": ["u=1", "v=1"]) it
derives, body by body:
  N1  no elevation (the same knot spans: trilinear, C0 at every knot line)
  N2  the scene as it is
  N3  "elevate": ["u=2", "v=2"]
  L2  no elevation, Lagrange elements of order 2, in every direction the most elements whose
      nodes are no more than N2's control points there (`mortise convert --matched`'s rule):
      floor((n + 1) / 2) of n spans where N2 is quadratic (half the elements, the paper's
      comparison at one contact surface resolution), floor(n / 2) (at least 1) where it is
      linear (through the thickness: the slab's 2 linear spans, 3 control points, become 1
      quadratic element, 3 nodes)
runs `mortise analyze` on each and prints one table row per variant: steps converged (of the
scene's), the Newton iterations per step (median of the steps, and the most of any increment a
step was cut back into; a step that ends with a relaxation counts its Newton solves, not its
damped updates), cutbacks, the damped updates of each relaxation across a snap, seconds and the
oscillation measure of the reactions that `mortise` writes to summary.json.

--max-iterations sets the scenes' solver.max_iterations (the issue's limit is 10). --eps-n runs
each variant once per value of the contact pairs' eps_N (AL's answer does not depend on it, its
Newton path does: an ensemble that tells a rule from the luck of one path).

Usage: bench/ironing_study.py SCENE [--mortise build/cli/mortise] [--out out/ironing_study]
       [--variants N1,L2,N2,N3] [--max-iterations N] [--eps-n 8,9,11,12]
Writes OUT/RUN.json (the scene), OUT/RUN/ (the run) and OUT/study.json, RUN the variant's name
(with _epsX for --eps-n).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys


def variant(scene, name, scene_dir):
    result = json.loads(json.dumps(scene))
    for body in result["bodies"]:
        geometry = body["geometry"]
        if not os.path.isabs(geometry):
            body["geometry"] = os.path.normpath(os.path.join(scene_dir, geometry))
        refine = body.setdefault("refine", {})
        if name == "N2":
            continue
        elevation = dict(entry.split("=") for entry in refine.pop("elevate", []))
        if name == "N3":
            refine["elevate"] = ["u=2", "v=2"]
        elif name == "L2":
            spans = []
            for entry in refine.get("h", []):
                direction, count = entry.split("=")
                # N2's control points there: n + p (p = 1 + its elevation of the trilinear
                # geometry); L2 gets the most elements whose 2 m + 1 nodes are no more.
                points = int(count) + 1 + int(elevation.get(direction, 0))
                count = str(max(1, (points - 1) // 2))
                spans.append(direction + "=" + count)
            refine["h"] = spans
            body["discretization"] = {"type": "lagrange", "order": 2}
        if not refine:
            body.pop("refine")
    result["description"] = name + " variant of: " + scene.get("description", "")
    return result


def percent(value):
    """A fraction as a percentage ("-" where the sliding part is shorter than one window)."""
    return "-" if value is None else f"{value:.2%}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("--mortise", default="build/cli/mortise")
    parser.add_argument("--out", default="out/ironing_study")
    parser.add_argument("--variants", default="N1,L2,N2,N3")
    parser.add_argument("--max-iterations", type=int)
    parser.add_argument("--eps-n", help="comma-separated values of the pairs' eps_N")
    args = parser.parse_args()
    with open(args.scene) as f:
        scene = json.load(f)
    os.makedirs(args.out, exist_ok=True)
    rows = {}
    print("| variant | dofs | steps converged | iterations per step (median / max) | cutbacks "
          "| relaxations (damped updates) | seconds | oscillation Rz / Rx |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    runs = []
    for name in args.variants.split(","):
        derived = variant(scene, name, os.path.dirname(os.path.abspath(args.scene)))
        if args.max_iterations:
            derived.setdefault("solver", {})["max_iterations"] = args.max_iterations
        if not args.eps_n:
            runs.append((name, derived))
            continue
        for eps in args.eps_n.split(","):
            copy = json.loads(json.dumps(derived))
            for pair in copy.get("contact", []):
                pair["eps_N"] = float(eps)
            runs.append((f"{name}_eps{eps}", copy))
    for name, derived in runs:
        path = os.path.join(args.out, name + ".json")
        with open(path, "w") as f:
            json.dump(derived, f, indent=1)
        run = subprocess.run([args.mortise, "analyze", path, "-q", "-o",
                              os.path.join(args.out, name)], capture_output=True, text=True)
        summary_path = os.path.join(args.out, name, "summary.json")
        if not os.path.exists(summary_path):
            sys.exit(f"{name}: no summary.json; mortise said: {run.stderr.strip()}")
        with open(summary_path) as f:
            summary = json.load(f)
        steps = summary.get("steps", [])

        def newton(step):  # (a step that ends with a relaxation: its Newton solves before it)
            solves = step.get("substep_iterations") or []
            if step.get("relaxation_iterations"):
                return solves
            return solves or [step["iterations"]]

        iterations = [newton(s)[-1] for s in steps if newton(s)]
        most = max((max(newton(s)) for s in steps if newton(s)), default=None)
        relaxations = [s["relaxation_iterations"] for s in steps
                       if s.get("relaxation_iterations")]
        oscillation = next(iter(summary.get("oscillation", {}).values()), {})
        rows[name] = {"status": summary["status"], "dofs": summary["dofs"],
                      "steps_converged": len(steps), "steps": derived["steps"],
                      "iterations": iterations,
                      "substep_iterations": [s.get("substep_iterations") for s in steps],
                      "cutbacks": sum(s["cutbacks"] for s in steps),
                      "relaxation_iterations": relaxations,
                      "seconds": summary.get("seconds"), "oscillation": oscillation,
                      "error": run.stderr.strip() if run.returncode else ""}
        it = (f"{statistics.median(iterations):g} / {most}" if iterations else "-")
        osc = (f"{percent(oscillation.get('Rz'))} / {percent(oscillation.get('Rx'))}"
               if oscillation else "-")
        print(f"| {name} | {summary['dofs']} | {len(steps)} / {derived['steps']} | {it} "
              f"| {rows[name]['cutbacks']} | {' '.join(map(str, relaxations)) or '-'} "
              f"| {summary.get('seconds', 0):.0f} | {osc} |", flush=True)
        if run.returncode:
            print(f"  {name}: {run.stderr.strip()}", flush=True)
    with open(os.path.join(args.out, "study.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
