#!/usr/bin/env bash
# The scripts for the tools of the field, in the tools themselves (ctest BlenderImport and
# ParaViewView): a short run with PLY and VTU frames, then
#   blender: scripts/blender_import.py loads it and saves a .blend, which a second Blender
#            opens and tests/viewers/blender_check.py checks against the PLY frames;
#   paraview: scripts/paraview_view.py saves a picture and the frames' pictures (pvpython,
#            off-screen in Xvfb), checked by tests/viewers/paraview_check.py.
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
  paraview) need pvpython Xvfb ;;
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
    # One X server for the three pictures. Xvfb picks a free display itself and writes its
    # number to -displayfd once it accepts connections, so pvpython never connects to a
    # server that is still starting, nor to another test's (xvfb-run -a raced both under -j2).
    # -noreset: by default Xvfb resets when its last client leaves, and a client that
    # connects during the reset is dropped before it is accepted (CI: the second pvpython
    # got "bad X server connection" right after the first had exited).
    display_file=$work/display
    Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset 3> "$display_file" \
      2> "$work/xvfb.log" &
    xvfb_pid=$!
    trap 'kill "$xvfb_pid" 2> /dev/null; wait "$xvfb_pid" 2> /dev/null || true' EXIT
    for _ in $(seq 100); do
      [[ -s $display_file ]] && break
      kill -0 "$xvfb_pid" 2> /dev/null || { echo "Xvfb did not start:"; cat "$work/xvfb.log"; exit 1; }
      sleep 0.1
    done
    [[ -s $display_file ]] || { echo "Xvfb gave no display in 10 s"; exit 1; }
    export DISPLAY=:$(head -n 1 "$display_file")
    pvpython "$source/scripts/paraview_view.py" "$run" --phase light --out "$work/light.png" \
      --size 320x240
    pvpython "$source/scripts/paraview_view.py" "$run" --phase heavy --all --out "$work/frames.png" \
      --size 160x120
    pvpython "$source/tests/viewers/paraview_check.py" "$run" "$work/light.png" 320 240 "$work/frames" 160 120
    # Bad input: exit 2 naming what is wrong.
    if out=$(pvpython "$source/scripts/paraview_view.py" "$run" --phase foam 2>&1); then
      echo "an unknown phase was accepted"; exit 1
    fi
    grep -q "light, heavy\|heavy, light" <<< "$out" || { echo "no phase list in: $out"; exit 1; }
    ;;
esac
echo "test_viewers.sh: $tool ok"
