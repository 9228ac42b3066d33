#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan, UBSan) in build-fuzz/ and runs each for
# SECONDS (default 60) on a seed corpus from samples/ and tests/data/. New inputs and any crash
# go to out/fuzz/TARGET/; the script fails if a target finds anything.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET ...]
#        (TARGET: geometry_json gismo_xml scene msh overrides)
#        scripts/fuzz.sh ci   (CI: a fixed seed and a fixed number of inputs per target, about a
#                              minute each, so that a CI run repeats a run that passed here)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift || true
declare -A ci_runs=([geometry_json]=150000 [gismo_xml]=150000 [scene]=40000 [msh]=20000
                    [overrides]=20000)
targets=("$@")
((${#targets[@]})) || targets=(geometry_json gismo_xml scene msh overrides)
build="$root/build-fuzz"
CXX=clang++ CC=clang cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMORTISE_FUZZ=ON -DMORTISE_BUILD_TESTS=OFF -DMORTISE_BUILD_BENCH=OFF > /dev/null
cmake --build "$build" --target fuzz_targets mortise
work="$root/out/fuzz"
seed() { # seed TARGET FILE...: copy the seed files into the target's seed folder
  local dir="$work/$1/seeds"
  mkdir -p "$dir"
  shift
  cp "$@" "$dir/"
}
rm -rf "$work"
seed geometry_json "$root"/samples/geometry/*.json
seed gismo_xml "$root"/tests/data/gismo/*.xml "$root/tests/data/closed_cylinder.xml"
# the sample scenes without their refinement (the coarse models discretize in milliseconds; a
# paper-size one takes seconds under the sanitizers and would starve the campaign)
mkdir -p "$work/scene/seeds"
for scene in $(ls "$root"/samples/*/*.json | grep -v /geometry/); do
  /usr/bin/python3 - "$scene" "$work/scene/seeds/$(basename "$scene")" << 'PY'
import json, sys
scene = json.load(open(sys.argv[1]))
for body in scene.get("bodies", []):
    body.pop("refine", None)
    body.get("discretization", {}).pop("matched", None)
json.dump(scene, open(sys.argv[2], "w"), indent=1)
PY
done
mkdir -p "$work/msh/seeds"
for geometry in ironing_block die hertz_shell; do # .msh files of the sample bodies, two orders
  for order in 1 2; do
    "$build/cli/mortise" convert "$root/samples/geometry/$geometry.json" --to lagrange \
      --order $order -o "$work/msh/seeds/${geometry}_$order.msh" > /dev/null
  done
done
"$build/cli/mortise" convert "$root/samples/geometry/die.json" --to lagrange --msh-version 2.2 \
  -o "$work/msh/seeds/die_v22.msh" > /dev/null
cp "$root/tests/data/damaged.msh" "$work/msh/seeds/"
seed overrides "$root"/fuzz/seeds/overrides/*.txt
status=0
for t in "${targets[@]}"; do
  mkdir -p "$work/$t/corpus"
  if [[ $seconds == ci ]]; then
    budget=(-seed=1 -runs="${ci_runs[$t]}")
    echo "fuzz_$t: ${ci_runs[$t]} inputs, seed 1"
  else
    budget=(-max_total_time="$seconds")
    echo "fuzz_$t: $seconds s"
  fi
  if ! "$build/fuzz/fuzz_$t" "${budget[@]}" -timeout=25 -rss_limit_mb=4096 \
    -max_len=16384 -print_final_stats=1 -artifact_prefix="$work/$t/" \
    "$work/$t/corpus" "$work/$t/seeds" > "$work/$t/log.txt" 2>&1; then
    echo "fuzz_$t FOUND A PROBLEM: see $work/$t/log.txt and the input beside it"
    tail -40 "$work/$t/log.txt"
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$t/log.txt" || true
done
exit $status
