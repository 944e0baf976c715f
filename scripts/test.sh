#!/usr/bin/env bash
# Sets up, builds (Release, warnings as errors) and runs the whole test suite.
# Slow scenarios (label "slow") are left out; run them with: ctest --test-dir build -L slow
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMIXSPH_WERROR=ON
cmake --build build -j2
ctest --test-dir build -j2 --output-on-failure --label-exclude slow
