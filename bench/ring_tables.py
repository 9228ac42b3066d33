#!/usr/bin/env python3
"""The elastic ring's Tables 1 and 2 (the paper's sect. 6.2; BENCHMARKS.md).

Table 1: the largest first step (the magnitude of the prescribed Uz) that converges without a
cutback, for the augmented Lagrangian and for penalty with eps_N = 1e1 ... 1e4: the largest size
below which every first step converges. The sizes that converge need not form an interval
(a failure can sit among sizes that converge), so a bisection between a step that converges and
one that does not finds some edge of that set, not its first one, unless the bracket holds no
other failure: the sizes are scanned upward from 0.0005 by a factor of --growth (1.05) to the
first that fails, and bisected between it and the last that converged. --grid H also runs every first step H, 2 H, ... up to 0.25 and
reports, per method, the sizes that converge, the first that fails and the largest that
converges.
Table 2: the residual norms of one representative step of size 0.0071 (the 10th) with AL.

Usage: bench/ring_tables.py [--mortise build/cli/mortise] [--scene samples/ring/ring_n2.json]
       [--out out/ring_tables] [--growth 1.05] [--bisections 7] [--grid 0.005]
       [--svg bench/results/ring]
Writes OUT/tables.json, prints both tables and plots them beside the paper's values
(SVG_table1.svg: the largest first steps, SVG_table2.svg: the residuals). Each trial is one
`mortise analyze` run.
"""
import argparse
import json
import math
import os
import subprocess
import sys

from svg_chart import bar_chart, line_chart

# The paper's Tables 1 and 2 (sect. 6.2)
PAPER_TABLE1 = [0.0208, 0.0139, 0.0083, 0.0071, 0.0036]
PAPER_TABLE2 = [1.0, 2.5e-3, 3.5e-5, 7.0e-10]


def run(mortise, scene, out, name):
    path = os.path.join(out, name + ".json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    result = subprocess.run([mortise, "analyze", path, "-q", "-o", os.path.join(out, name)],
                            capture_output=True, text=True)
    summary_path = os.path.join(out, name, "summary.json")
    if not os.path.exists(summary_path):
        sys.exit(f"{name}: no summary.json; mortise said: {result.stderr.strip()}")
    with open(summary_path) as f:
        return json.load(f)


def first_step(base, method, eps_N, size):
    """The ring scene reduced to its first step, Uz = -size, no cutback, no VTK output.

    Newton alone, as in the paper's Table 1: no relaxation (the damped updates would take any
    step, and the table would measure them instead of the contact method)."""
    scene = json.loads(json.dumps(base))
    for c in scene["boundary_conditions"]:
        if "displacement" in c:
            c["displacement"]["z"] = -size
    scene["steps"] = 1
    scene["solver"] = {"max_cutbacks": 0, "max_iterations": 20, "max_relaxation_iterations": 0}
    scene["output"] = {"vtu": False}
    pair = scene["contact"][0]
    pair["method"] = method
    pair["eps_N"] = eps_N
    return scene


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mortise", default="build/cli/mortise")
    parser.add_argument("--scene", default="samples/ring/ring_n2.json")
    parser.add_argument("--out", default="out/ring_tables")
    parser.add_argument("--growth", type=float, default=1.05,
                        help="the factor between scanned first steps")
    parser.add_argument("--bisections", type=int, default=7)
    parser.add_argument("--grid", type=float, help="also every first step on this grid")
    parser.add_argument("--svg", default="bench/results/ring", help="the plots' path prefix")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with open(args.scene) as f:
        base = json.load(f)
    scene_dir = os.path.dirname(os.path.abspath(args.scene))
    for body in base["bodies"]:  # geometry paths relative to the scene, made absolute
        if isinstance(body["geometry"], str):
            body["geometry"] = os.path.join(scene_dir, body["geometry"])

    table1 = []
    for method, eps_N in [("al", 10.0), ("penalty", 1e1), ("penalty", 1e2), ("penalty", 1e3),
                          ("penalty", 1e4)]:
        good, bad = 0.0, None
        size = 0.0005
        while bad is None and size <= 0.25:  # up to the first step that fails
            name = f"t1_{method}_{eps_N:g}_{size:.6f}"
            ok = run(args.mortise, first_step(base, method, eps_N, size), args.out,
                     name)["status"] == "converged"
            if ok:
                good, size = size, args.growth * size
            else:
                bad = size
        for _ in range(args.bisections if bad is not None else 0):
            size = 0.5 * (good + bad)
            name = f"t1_{method}_{eps_N:g}_{size:.6f}"
            if run(args.mortise, first_step(base, method, eps_N, size), args.out,
                   name)["status"] == "converged":
                good = size
            else:
                bad = size
        row = {"method": method, "eps_N": eps_N, "largest_first_step": good,
               "first_failing": bad}
        print(f"Table 1: {method:8s} eps_N {eps_N:8g}: largest first step {good:.4f} " +
              (f"(fails at {bad:.4f})" if bad is not None else "(every size up to 0.25)"),
              flush=True)
        if args.grid:
            count = int(0.25 / args.grid + 1e-9)
            sizes = [round(args.grid * k, 10) for k in range(1, count + 1)]
            converged = [size for size in sizes if run(
                args.mortise, first_step(base, method, eps_N, size), args.out,
                f"grid_{method}_{eps_N:g}_{size:.6f}")["status"] == "converged"]
            failing = [size for size in sizes if size not in converged]
            row["grid"] = {"step": args.grid, "converged": converged,
                           "first_failing": failing[0] if failing else None,
                           "largest_converged": converged[-1] if converged else None}
            print(f"  grid of {args.grid:g}: {len(converged)} of {len(sizes)} converge, the "
                  f"first failing {row['grid']['first_failing']}, the largest converging "
                  f"{row['grid']['largest_converged']}: " +
                  " ".join(f"{size:g}" for size in converged), flush=True)
        table1.append(row)

    scene = json.loads(json.dumps(base))
    n = 10
    for c in scene["boundary_conditions"]:
        if "displacement" in c:
            c["displacement"]["z"] = -0.0071 * n
    scene["steps"] = n
    scene["output"] = {"vtu": False}
    summary = run(args.mortise, scene, args.out, "t2_al")
    if summary["status"] != "converged":
        sys.exit("Table 2: the run of 10 steps of 0.0071 did not converge")
    residuals = summary["steps"][n - 1]["residuals"]
    table2 = [r / residuals[0] for r in residuals]
    print("Table 2 (AL, step 10 of size 0.0071), |r| / |r_0|: " +
          ", ".join(f"{r:.2e}" for r in table2))
    with open(os.path.join(args.out, "tables.json"), "w") as f:
        json.dump({"table1": table1, "table2": {"step": n, "step_size": 0.0071,
                                                  "relative_residuals": table2}}, f, indent=1)
    bar_chart(args.svg + "_table1.svg",
              ["AL" if r["method"] == "al" else "P 1e%d" % round(math.log10(r["eps_N"])) for r in table1],
              ["the paper", "mortise"], [PAPER_TABLE1, [r["largest_first_step"] for r in table1]],
              "largest first step |Uz|")
    line_chart(args.svg + "_table2.svg",
               [("the paper", list(enumerate(PAPER_TABLE2))), ("mortise", list(enumerate(table2)))],
               "Newton iteration of step 10 (AL, size 0.0071)", "|r| / |r_0|", log_y=True)


if __name__ == "__main__":
    main()
