#!/usr/bin/env bash
# InstalledPackage (cmake/package.cmake): installs this build into a folder of the build tree,
# builds examples/ against the installed package alone, and checks that the example, driving
# the library, computes what `mixsph run` computes: the same last frame, byte for byte, and
# the phase volumes of stats.csv's last row. filtration_small has an emitter, walls sampled
# from a solid of revolution and controls, all of which the library must build from the scene.
#
#   test_package.sh CMAKE BUILD_DIR SOURCE_DIR MIXSPH CXX_COMPILER
set -euo pipefail
cmake=$1 build=$2 source=$3 mixsph=$4 cxx=$5
work=$build/package-test
rm -rf "$work"
mkdir -p "$work"

step() {  # step NAME COMMAND...: runs it with its output in NAME.log, shown if it fails
  local name=$1
  shift
  if ! "$@" > "$work/$name.log" 2>&1; then
    echo "test_package: $name failed: $*" >&2
    cat "$work/$name.log" >&2
    exit 1
  fi
}

step install "$cmake" --install "$build" --prefix "$work/prefix"
test -f "$work/prefix/lib/cmake/mixsph/mixsphConfig.cmake" || { echo "no mixsphConfig.cmake installed" >&2; exit 1; }
test -f "$work/prefix/include/mixsph/io/simulation.hpp" || { echo "no headers installed" >&2; exit 1; }
test -x "$work/prefix/bin/mixsph" || { echo "no program installed" >&2; exit 1; }
# Only the installed prefix: the source tree's include path must not be needed.
step configure "$cmake" -S "$source/examples" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_CXX_COMPILER="$cxx"
step build "$cmake" --build "$work/build"

scene=$source/scenes/filtration_small.json
steps=300
step example "$work/build/step_scene" "$scene" $steps --threads 1 --ply "$work/example.ply"
step run "$mixsph" run "$scene" --steps $steps --threads 1 --format ply -o "$work/run" -q

last=$(ls "$work/run/frames"/frame_*.ply | tail -n 1)
if ! cmp -s "$work/example.ply" "$last"; then
  echo "test_package: the example's state after $steps steps differs from the program's ($last)" >&2
  exit 1
fi

python3 - "$work/example.log" "$work/run/stats.csv" <<'PY'
import csv, sys
example = open(sys.argv[1]).read().split("\n")
rows = list(csv.DictReader(open(sys.argv[2])))
last = rows[-1]
phases = [line.split() for line in example if line.startswith("phase ")]
assert len(phases) == 2, f"expected 2 phases in the example's output, got {len(phases)}"
particles = int(next(l for l in example if l.startswith("particles ")).split()[1])
assert particles == int(last["n_fluid"]), f"particles {particles} != stats.csv {last['n_fluid']}"
assert particles > 0
for line in phases:
    k, volume = int(line[1]), float(line[4])
    expected = float(last[f"volume_{k}"])
    assert abs(volume - expected) <= 1e-8 * expected, f"phase {k}: volume {volume} != stats.csv {expected}"
print(f"{particles} particles; volumes match stats.csv")
PY
