#!/usr/bin/env bash
# One pass over issue 4's benchmark targets (docs/performance.md, Targets): every shipped scene
# on 2 threads, then transport.json and unmixing.json without correction, with kept fluxes,
# with the equilibrium model, on 1 thread and on 2, one row per run. Rows of one pass are
# compared with each other: this machine's speed drifts between passes.
#   scripts/bench-targets.sh [build/mixsph]
set -euo pipefail
cd "$(dirname "$0")/.."
mixsph=${1:-build/mixsph}
row() {  # label, then the bench arguments
  local label=$1
  shift
  "$mixsph" bench "$@" --json | python3 -c "
import json, sys
d = json.load(sys.stdin)
keys = ['neighbors_ms', 'density_ms', 'momentum_ms', 'transport_ms', 'ms_per_step', 'sec_per_frame',
        'peak_rss_bytes_per_particle']
print('$label'.ljust(24), *(f'{d[k]:9.2f}' for k in keys), d['N'], d['boundary_particles'])"
}
echo "case                     neighbors   density  momentum transport   ms/step   s/frame  peak B/p  N  N_boundary"
for scene in transport unmixing transport_small unmixing_small; do row "$scene" "scenes/$scene.json" --threads 2; done
for scene in transport unmixing; do
  row "$scene none" "scenes/$scene.json" --threads 2 --set model.transport.correction=none
  row "$scene kept fluxes" "scenes/$scene.json" --threads 2 --set model.transport.keep_fluxes=true
  row "$scene equilibrium" "scenes/$scene.json" --threads 2 --set model.type=equilibrium
  row "$scene 1 thread" "scenes/$scene.json" --threads 1
  row "$scene 2 threads" "scenes/$scene.json" --threads 2
done
