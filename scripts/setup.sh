#!/usr/bin/env bash
# Installs what mixsph needs to build and test, from Debian's packages (Debian 12).
# Safe to run again: apt-get skips what is already installed. With --viewers, also Blender and
# ParaView (with xvfb to run it off-screen), for the tests of scripts/blender_import.py and
# scripts/paraview_view.py.
set -euo pipefail

packages=(
  g++ cmake make git            # toolchain
  nlohmann-json3-dev            # scene files
  libcli11-dev                  # command line
  libgtest-dev libgmock-dev     # tests
  libbenchmark-dev              # bench/
  python3                       # small test helpers
  gnuplot-nox                   # mixsph plot, experiments
  libpng-dev                    # mixsph render
  zlib1g-dev                    # checkpoints (CRC-32)
  libtinyobjloader-dev          # OBJ meshes (src/geometry)
  pybind11-dev python3-dev      # the Python module (python/)
  python3-numpy python3-pytest  # ... its arrays, and its tests (tests/python)
  libopenvdb-dev libboost-dev libboost-iostreams-dev  # mixsph surface (OpenVDB and what its CMake module asks for)
)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

# --viewers: also the tools of the field that tests/test_viewers.sh runs the scripts in.
# The tests read .vtu frames back with VTK's Python modules: python3-vtk9, or ParaView's
# python3-paraview, which carries them too and cannot be installed beside python3-vtk9.
if [ "${1:-}" = "--viewers" ]; then
  packages+=(blender paraview python3-paraview xvfb xauth)
elif installed python3-paraview; then
  packages+=(python3-paraview)
else
  packages+=(python3-vtk9)
fi

missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then SUDO=(); else SUDO=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -qq
"${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
