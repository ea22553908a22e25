#!/usr/bin/env bash
# The three 2-s holds at 116 1/s of docs/performance.md ("Round 3, second piece"): run V at `fast`,
# run V with redistribution every 2 steps, run VI at `fast`, each from the top-decade study's
# relaxed state (run VI's is made here first), 1 thread each; about 15-30 min each on a quiet core.
# Results in out/round3/<name>/; compare with workflow/results/top_decade/run_V/summary.csv.
set -euo pipefail
cd "$(dirname "$0")/../.."
mkdir -p out/round3
[ -f out/round3/relax_VI/relaxed_state.json ] ||
  build/shear --config workflow/results/top_decade/pipelines/run_VI_relax.json --out out/round3/relax_VI --relax-only --threads 1
for name in ${@:-V_fast V_every2 VI_fast}; do
  build/shear --config bench/round3/$name.json --out out/round3/$name --threads 1
done
