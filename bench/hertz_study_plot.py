#!/usr/bin/env python3
"""The Hertz study's plots: the contact pressure p / p0 against r / a of every discretization
of one mesh level (the runs of bench/hertz_study.sh), NURBS and Lagrange apart, beside Hertz's
p = p0 sqrt(1 - (r / a)^2). The samples of each run's profile (`*_profile.csv`) are averaged
in rings of width 0.02 a.

Usage: bench/hertz_study_plot.py OUT LEVEL [--svg bench/results/hertz_study]
       (OUT: bench/hertz_study.sh's output folder; writes SVG_LEVEL_nurbs.svg, _lagrange.svg)
"""
import argparse
import csv
import glob
import math
import os
import sys

from svg_chart import line_chart

WIDTH = 0.02


def ring_means(path):
    sums, counts = {}, {}
    with open(path) as f:
        for row in csv.DictReader(f):
            k = int(float(row["r/a"]) / WIDTH)
            sums[k] = sums.get(k, 0.0) + float(row["p/p0"])
            counts[k] = counts.get(k, 0) + 1
    return [((k + 0.5) * WIDTH, sums[k] / counts[k]) for k in sorted(sums) if (k + 0.5) * WIDTH <= 1.4]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("level")
    parser.add_argument("--svg", default="bench/results/hertz_study")
    args = parser.parse_args()
    hertz = [(t / 100, math.sqrt(max(0.0, 1 - (t / 100) ** 2))) for t in range(0, 141)]
    for family, variants in [("nurbs", ["N2", "N3", "N4"]), ("lagrange", ["L1", "L2", "L3", "L4"])]:
        series = []
        for variant in variants:
            found = glob.glob(os.path.join(args.out, "%s_%s" % (args.level, variant), "*_profile.csv"))
            if found:
                series.append((variant, ring_means(found[0])))
        if not series:
            sys.exit("hertz_study_plot.py: no profiles of level %s in %s" % (args.level, args.out))
        line_chart("%s_%s_%s.svg" % (args.svg, args.level, family), series, "r / a",
                   "p / p0 (mean over rings of 0.02 a)", reference=("Hertz", hertz), markers=False)


if __name__ == "__main__":
    main()
