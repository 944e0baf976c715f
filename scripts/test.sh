#!/usr/bin/env bash
# Sets up, builds (Release, warnings as errors) and runs the whole test suite.
# Slow scenarios (label "slow") are left out; run them with: ctest --test-dir build -L slow
#
# scripts/test.sh --sanitize: instead, a build with AddressSanitizer (leaks included) and
# UndefinedBehaviorSanitizer in build-sanitize (-O1 with line tables and assertions, not tuned
# to the machine) runs the unit tests (ctest -L unit) and 200 steps of each small scene. A
# sanitizer's first report ends the program that has it; the script goes on and fails at the end.
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize=0
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1 ;;
    *)
      echo "usage: scripts/test.sh [--sanitize]" >&2
      exit 2
      ;;
  esac
done

scripts/setup.sh
if [ "$sanitize" -eq 0 ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMIXSPH_WERROR=ON
  cmake --build build -j2
  ctest --test-dir build -j2 --output-on-failure --label-exclude slow
  exit 0
fi

start=$SECONDS
elapsed() { echo "sanitize: $1 ($((SECONDS - start)) s so far)"; }
# An error ends the program that has it, and so the test or the run (exit status not 0).
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"

# MIXSPH_SANITIZE: -fsanitize=address,undefined,float-cast-overflow, no recovery (CMakeLists.txt).
# -O1 -g1 compiles in about half the time of -O2 -g and runs about as fast under the sanitizers.
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DMIXSPH_SANITIZE=ON -DMIXSPH_NATIVE=OFF -DMIXSPH_BUILD_BENCH=OFF -DMIXSPH_BUILD_PYTHON=OFF
# Only what runs: the program and the unit tests' executables (tests that are not built are
# left out of ctest -L unit).
mapfile -t unit_targets < <(grep -hoE 'mixsph_test\([A-Za-z0-9_]+ +unit' tests/CMakeLists.txt cmake/*.cmake |
  sed -E 's/mixsph_test\(([A-Za-z0-9_]+) +unit/\1/')
cmake --build build-sanitize -j2 --target mixsph "${unit_targets[@]}"
elapsed "built mixsph and ${#unit_targets[@]} unit-test executables"

failed=()
# The scene fuzzing with a quarter of its inputs (a sanitized input costs about ten times as much).
if MIXSPH_FUZZ_ITERATIONS="${MIXSPH_FUZZ_ITERATIONS:-25000}" \
  ctest --test-dir build-sanitize -j2 --output-on-failure -L unit; then
  elapsed "unit tests passed"
else
  failed+=("unit tests")
  elapsed "unit tests FAILED"
fi

# A few hundred steps of every small scene, through the program as a user runs it.
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for scene in scenes/*_small.json scenes/transport_three_phases.json; do
  name=$(basename "$scene" .json)
  t=$SECONDS
  if build-sanitize/mixsph run "$scene" -o "$out/$name" --steps 200 -q --threads 2; then
    echo "sanitize: $name, 200 steps in $((SECONDS - t)) s"
  else
    failed+=("$scene")
    echo "sanitize: $name FAILED after $((SECONDS - t)) s"
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  elapsed "FAILED: ${failed[*]}"
  exit 1
fi
elapsed "all passed"
