#!/usr/bin/env bash
# The scripts for the tools of the field, in the tools themselves (ctest BlenderImport and
# ParaViewView): a short run with PLY and VTU frames, then
#   blender: scripts/blender_import.py loads it and saves a .blend, which a second Blender
#            opens and tests/viewers/blender_check.py checks against the PLY frames;
#   paraview: scripts/paraview_view.py saves a picture and the frames' pictures (pvpython,
#            off-screen in xvfb), checked by tests/viewers/paraview_check.py.
# Exit 77 (skipped, with the reason) when the tool is not installed.
#   usage: test_viewers.sh blender|paraview MIXSPH SOURCE_DIR WORK_DIR
set -euo pipefail
tool=$1 mixsph=$2 source=$3 work=$4

need() {
  for program in "$@"; do
    if ! command -v "$program" > /dev/null; then
      echo "SKIPPED: $program is not installed (Debian: scripts/setup.sh --viewers)"
      exit 77
    fi
  done
}
case $tool in
  blender) need blender ;;
  paraview) need pvpython xvfb-run ;;
  *) echo "test_viewers.sh: unknown tool $tool" >&2; exit 2 ;;
esac

rm -rf "$work"
mkdir -p "$work"
run=$work/run
"$mixsph" run "$source/scenes/unmixing_small.json" --out "$run" --quiet --steps 24 --threads 1 \
  --set time.frame_rate=1000 --set 'output.formats=["ply","vtu"]'

case $tool in
  blender)
    blender -b --factory-startup -noaudio --python-exit-code 1 -P "$source/scripts/blender_import.py" -- \
      "$run" --save "$work/run.blend"
    blender -b -y --factory-startup -noaudio "$work/run.blend" --python-exit-code 1 \
      -P "$source/tests/viewers/blender_check.py" -- "$run" "$source/scripts"
    ;;
  paraview)
    xvfb-run -a pvpython "$source/scripts/paraview_view.py" "$run" --phase light --out "$work/light.png" \
      --size 320x240
    xvfb-run -a pvpython "$source/scripts/paraview_view.py" "$run" --phase heavy --all --out "$work/frames.png" \
      --size 160x120
    pvpython "$source/tests/viewers/paraview_check.py" "$run" "$work/light.png" 320 240 "$work/frames" 160 120
    # Bad input: exit 2 naming what is wrong.
    if out=$(xvfb-run -a pvpython "$source/scripts/paraview_view.py" "$run" --phase foam 2>&1); then
      echo "an unknown phase was accepted"; exit 1
    fi
    grep -q "light, heavy\|heavy, light" <<< "$out" || { echo "no phase list in: $out"; exit 1; }
    ;;
esac
echo "test_viewers.sh: $tool ok"
