#!/bin/bash
# Issue 41's targets, measured (docs/performance.md, "Round 4: where the targets stand"): the
# study's pipeline on 1 and 2 threads and two 1-thread jobs side by side (three rounds, in turn),
# the cost per node-step from 60 to 15,360 bubbles, and LAMMPS beside it (two rounds; needs the
# lammps package). Run from the repository's root after scripts/build.sh:
#   bench/round4/targets.sh OUT [PID ...]
# Every PID given (a study's running jobs) is stopped with SIGSTOP for the measurement and
# continued afterwards, so that the figures are quiet. Each round also times bench/round4/control.cc
# on 1 and 2 threads (independent arithmetic): the VM's second vCPU varies from minute to minute
# (docs/performance.md, "Bubble order and the second thread"), and the 2-thread figures mean
# little without it. About 2 minutes.
set -euo pipefail
cd "$(dirname "$0")/../.."
[ $# -ge 1 ] || { echo "usage: bench/round4/targets.sh OUT [PID ...]" >&2; exit 2; }
out=$1; shift
[ -e "$out" ] && { echo "targets.sh: $out exists; give a new folder" >&2; exit 2; }
mkdir -p "$out"
pids="$*"
trap '[ -n "$pids" ] && kill -CONT $pids 2>/dev/null || true' EXIT
[ -n "$pids" ] && kill -STOP $pids
B="build/bench/dysmal-bench 5000 --study examples/runs/run_V.json"
date -u > "$out/when"
g++ -O2 -pthread bench/round4/control.cc -o "$out/control"
for r in 1 2 3; do
  echo "$("$out/control" 1) $("$out/control" 2)" > "$out/control_$r.log"
  $B --threads 1 > "$out/t1_$r.log" 2>&1
  $B --threads 2 > "$out/t2_$r.log" 2>&1
  $B --threads 1 > "$out/pairA_$r.log" 2>&1 & a=$!
  $B --threads 1 > "$out/pairB_$r.log" 2>&1 & b=$!
  wait $a $b
done
build/bench/dysmal-bench 3000 --study examples/runs/run_V.json --threads 1 --scaling \
  > "$out/scaling1.log" 2>&1
for r in 1 2; do
  /usr/bin/python3 bench/peers/lammps_rings.py --build build > "$out/peers_$r.log" 2>&1
done
date -u >> "$out/when"
grep -h "^threads=.*node-steps/s" "$out"/t1_*.log "$out"/t2_*.log "$out"/pair*.log
grep -h "^  [0-9]" "$out/scaling1.log"
grep -h "ours / LAMMPS" "$out"/peers_*.log
for r in 1 2 3; do
  awk -v r=$r '{printf "control, round %d: the second vCPU adds %.2fx (1 thread %.3f s, 2 threads %.3f s)\n", r, 2 * $1 / $2, $1, $2}' "$out/control_$r.log"
done
