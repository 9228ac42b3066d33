#!/usr/bin/env python3
"""Runs two or more builds of a Google Benchmark binary in turn and prints the medians.

    bench/compare.py --filter 'assembly_large/./1/' --runs 3 OLD/bench_analysis NEW/bench_analysis

Each run calls every binary once, one after the other, so that the machine's load falls on all of
them alike; the table holds per benchmark the median real time (ms) of each binary over the runs
and the ratio first / last (> 1: the last is faster). The environment passes through (set
OMP_NUM_THREADS, OPENBLAS_NUM_THREADS as the measurement needs).
"""

import argparse
import json
import statistics
import subprocess
import sys
from collections import defaultdict


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binaries", nargs="+", help="benchmark binaries, the baseline first")
    parser.add_argument("--filter", required=True, help="--benchmark_filter of every run")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--min-time", default="0.2", help="--benchmark_min_time")
    args = parser.parse_args()
    if len(args.binaries) < 2:
        sys.exit("compare.py: give at least two binaries")
    times = defaultdict(lambda: defaultdict(list))
    order = []
    for _ in range(args.runs):
        for k, binary in enumerate(args.binaries):
            out = subprocess.run([binary, f"--benchmark_filter={args.filter}",
                                  f"--benchmark_min_time={args.min_time}",
                                  "--benchmark_format=json"],
                                 check=True, capture_output=True, text=True).stdout
            for b in json.loads(out)["benchmarks"]:
                scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
                if b["name"] not in order:
                    order.append(b["name"])
                times[b["name"]][k].append(b["real_time"] * scale)
    if not order:
        sys.exit(f"compare.py: no benchmark matches {args.filter!r}")
    print("| benchmark | " + " | ".join(f"{b} ms" for b in args.binaries) + " | ratio |")
    print("| --- " * (len(args.binaries) + 2) + "|")
    for name in order:
        medians = [statistics.median(times[name][k]) for k in range(len(args.binaries))]
        print(f"| {name} | " + " | ".join(f"{m:.1f}" for m in medians) +
              f" | {medians[0] / medians[-1]:.2f}x |")


if __name__ == "__main__":
    main()
