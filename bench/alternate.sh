#!/bin/bash
# Alternates two dysmal-bench commands (A, B, A, B, ...) ROUNDS times and prints, per thread
# count, the medians and the per-round ratio A/B: the way to compare two builds on a machine
# whose speed drifts (docs/performance.md). usage: bench/alternate.sh ROUNDS "cmdA" "cmdB"
if [ $# -ne 3 ]; then echo "usage: bench/alternate.sh ROUNDS \"cmdA\" \"cmdB\"" >&2; exit 2; fi
R=$1; A=$2; B=$3
for r in $(seq $R); do
  a=$(eval "$A" 2>&1 | grep -E "^threads=[12]: [0-9]+ steps" | sed -E 's/threads=([12]).* ([0-9.e+]+) node-steps.*/\1 \2/')
  b=$(eval "$B" 2>&1 | grep -E "^threads=[12]: [0-9]+ steps" | sed -E 's/threads=([12]).* ([0-9.e+]+) node-steps.*/\1 \2/')
  echo "A: $(echo $a) | B: $(echo $b)"
done | tee "${ALT_LOG:-/dev/null}" | /usr/bin/python3 -c '
import sys,statistics as st
ra={1:[],2:[]};A={1:[],2:[]};B={1:[],2:[]}
for line in sys.stdin:
  print(line.rstrip())
  a,b=line.split("|"); a=a.split()[1:]; b=b.split()[1:]
  da=dict(zip(map(int,a[0::2]),map(float,a[1::2]))); db=dict(zip(map(int,b[0::2]),map(float,b[1::2])))
  for t in da:
    if t in db: ra[t].append(da[t]/db[t]); A[t].append(da[t]); B[t].append(db[t])
for t in (1,2):
  if ra[t]: print(f"threads={t}: A median {st.median(A[t]):.4g} B median {st.median(B[t]):.4g} ratio A/B median {st.median(ra[t]):.3f} [{min(ra[t]):.3f},{max(ra[t]):.3f}]")
'
