#!/usr/bin/env bash
# All set-up and the whole test suite, as CI runs it: installs the packages, builds with warnings as
# errors and runs the tests, then builds again with AddressSanitizer and UndefinedBehaviorSanitizer
# and runs the tests once more.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"

echo "== build (Release, -Werror)"
"$root/scripts/build.sh" "$root/build-ci" -DMORTISE_WERROR=ON
echo "== tests"
ctest --test-dir "$root/build-ci" --output-on-failure --parallel "$(nproc)"

echo "== build (AddressSanitizer + UndefinedBehaviorSanitizer)"
"$root/scripts/build.sh" "$root/build-sanitize" -DMORTISE_WERROR=ON -DMORTISE_SANITIZE=ON \
  -DMORTISE_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
echo "== tests under the sanitizers"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$root/tests/lsan.supp":print_suppressions=0 \
  ctest --test-dir "$root/build-sanitize" --output-on-failure --parallel "$(nproc)"
