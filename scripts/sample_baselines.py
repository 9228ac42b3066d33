#!/usr/bin/env python3
"""Every sample's summary.json against a stored baseline.

    scripts/sample_baselines.py capture [--full] [--binary B] [SCENE ...]
    scripts/sample_baselines.py check   [--full] [--binary B] [SCENE ...]

`capture` runs each sample scene (samples/*/*.json; with --full also the paper-size scenes that
have a `_short` variant) and stores its summary.json, without the timings, in
tests/baselines/<folder>/<scene>.json. `check` runs them again and compares every number with the
baseline: integers (iterations, cutbacks, counts) exactly, other numbers within `--relative`
(default 1e-10) of the larger of the two values and of the largest magnitude that key takes in
the baseline (so that a reaction of 1e-18, round-off beside forces of order 1, is compared on
the forces' scale). Strings and the document's shape must match. Exit status 1 if any differs.
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
BASELINES = ROOT / "tests" / "baselines"
IGNORED = {"seconds", "timing", "scene"}  # wall time, and the path the run was given


def sample_scenes(full):
    scenes = []
    for path in sorted((ROOT / "samples").glob("*/*.json")):
        if path.parent.name == "geometry":
            continue
        short = path.with_name(path.stem + "_short.json")
        if short.exists() and not full:
            continue
        scenes.append(path)
    return scenes


def baseline_of(scene):
    return BASELINES / scene.parent.name / scene.name


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in IGNORED}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def run(binary, scene, directory):
    out = pathlib.Path(directory) / scene.stem
    result = subprocess.run([str(binary), "analyze", str(scene), "-q", "-o", str(out),
                             "--set", 'output={"vtu": false, "report": false}'],
                            capture_output=True, text=True)
    summary = out / "summary.json"
    if not summary.exists():
        raise RuntimeError(f"{scene}: no summary.json (exit {result.returncode}):\n"
                           f"{result.stderr}")
    return result.returncode, strip(json.loads(summary.read_text()))


def magnitudes(value, key, scale):
    """The largest magnitude of every key's numbers, over the whole document."""
    if isinstance(value, dict):
        for k, v in value.items():
            magnitudes(v, k, scale)
    elif isinstance(value, list):
        for v in value:
            magnitudes(v, key, scale)
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        scale[key] = max(scale.get(key, 0.0), abs(value))


def compare(expected, actual, where, key, scale, relative, differences):
    if isinstance(expected, dict) and isinstance(actual, dict):
        for k in sorted(set(expected) | set(actual)):
            if k not in expected or k not in actual:
                differences.append(f"{where}.{k}: only in the {'run' if k in actual else 'baseline'}")
                continue
            compare(expected[k], actual[k], f"{where}.{k}", k, scale, relative, differences)
    elif isinstance(expected, list) and isinstance(actual, list):
        if len(expected) != len(actual):
            differences.append(f"{where}: {len(actual)} entries, baseline {len(expected)}")
            return
        for i, (e, a) in enumerate(zip(expected, actual)):
            compare(e, a, f"{where}[{i}]", key, scale, relative, differences)
    elif isinstance(expected, bool) or isinstance(actual, bool):
        if expected != actual:
            differences.append(f"{where}: {actual}, baseline {expected}")
    elif isinstance(expected, int) and isinstance(actual, int):
        if expected != actual:
            differences.append(f"{where}: {actual}, baseline {expected}")
    elif isinstance(expected, (int, float)) and isinstance(actual, (int, float)):
        bound = relative * max(abs(expected), abs(actual), scale.get(key, 0.0))
        if not (abs(expected - actual) <= bound or (math.isnan(expected) and math.isnan(actual))):
            differences.append(f"{where}: {actual!r}, baseline {expected!r} "
                               f"(difference {abs(expected - actual):.3g}, bound {bound:.3g})")
    elif expected != actual:
        differences.append(f"{where}: {actual!r}, baseline {expected!r}")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("action", choices=["capture", "check"])
    parser.add_argument("scenes", nargs="*", type=pathlib.Path)
    parser.add_argument("--full", action="store_true", help="also the paper-size scenes")
    parser.add_argument("--binary", type=pathlib.Path, default=ROOT / "build" / "cli" / "mortise")
    parser.add_argument("--relative", type=float, default=1e-10)
    args = parser.parse_args()
    scenes = [s.resolve() for s in args.scenes] or sample_scenes(args.full)
    failed = 0
    with tempfile.TemporaryDirectory(prefix="mortise_baselines") as directory:
        for scene in scenes:
            status, summary = run(args.binary, scene, directory)
            summary["exit_status"] = status
            baseline = baseline_of(scene)
            name = scene.relative_to(ROOT / "samples")
            if args.action == "capture":
                baseline.parent.mkdir(parents=True, exist_ok=True)
                baseline.write_text(json.dumps(summary, indent=1) + "\n")
                print(f"{name}: captured (exit {status})", flush=True)
                continue
            if not baseline.exists():
                print(f"{name}: no baseline", flush=True)
                failed += 1
                continue
            expected = json.loads(baseline.read_text())
            scale = {}
            magnitudes(expected, "", scale)
            differences = []
            compare(expected, summary, "summary", "", scale, args.relative, differences)
            print(f"{name}: {'agrees' if not differences else 'DIFFERS'}", flush=True)
            for d in differences[:20]:
                print(f"  {d}")
            if len(differences) > 20:
                print(f"  ... and {len(differences) - 20} more")
            failed += bool(differences)
    if args.action == "check":
        print(f"{len(scenes) - failed} of {len(scenes)} samples agree with their baselines")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
