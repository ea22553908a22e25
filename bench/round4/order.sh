#!/usr/bin/env bash
# Bubble order and the second thread (docs/performance.md, "Bubble order and the second thread").
# The bench's pipeline (run V's, 116 1/s) on three packs: the relaxed standard pack (numbered row
# by row, as the generator numbers it), the top decade's run IV at the end of its sweep (24 s of
# shear: its numbers mixed), and that state renumbered as the `renumber` post-step does on 2
# threads (the lower half of the bubbles by height first, each half keeping its order). Prints how many bubbles sit in the other thread's half, then alternating whole-process
# pairs (farm-bench) of the mixed against the renumbered state at 2 threads (fixed pool) and at 1,
# and a control: two threads of independent arithmetic against one (the VM's second vCPU).
#   bench/round4/order.sh OUT [PID ...]    (PIDs: processes to stop with SIGSTOP meanwhile)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=$(readlink -f "$1"); shift
mkdir -p "$out"/{fresh,mixed,sorted}
root=$(pwd)
bench=$root/build/bench/dysmal-bench
[ -x "$bench" ] || { echo "order.sh: build the bench first (scripts/build.sh)" >&2; exit 2; }
/usr/bin/python3 - "$out" <<'PY'
import gzip, json, sys
out = sys.argv[1]
fresh = json.load(open("bench_pack_240.json")) if __import__("os").path.exists("bench_pack_240.json") else None
mixed = json.load(gzip.open("workflow/results/top_decade/run_IV/final_state.json.gz"))
def mean_y(b): return sum(b["y"]) / len(b["y"])
# As the renumber post-step leaves it on 2 threads: the lower half of the bubbles by height first,
# each half in its present order.
bs = mixed["bubbles"]
rank = sorted(range(len(bs)), key=lambda i: mean_y(bs[i]))
lower = set(rank[:len(bs) // 2])
sorted_ = dict(mixed, bubbles=[b for i, b in enumerate(bs) if i in lower] + [b for i, b in enumerate(bs) if i not in lower])
for name, st in (("fresh", fresh), ("mixed", mixed), ("sorted", sorted_)):
    if st is None:
        continue
    json.dump(st, open(f"{out}/{name}/bench_pack_240.json", "w"))
    bs = st["bubbles"]; h = len(bs) // 2; med = sorted(map(mean_y, bs))[h]
    other = sum((i < h) != (mean_y(b) < med) for i, b in enumerate(bs))
    print(f"{name}: {other} of {len(bs)} bubbles in the other thread's half of the box")
PY
[ -f "$out/fresh/bench_pack_240.json" ] || rmdir "$out/fresh"
trap '[ $# -gt 0 ] && kill -CONT "$@" 2>/dev/null || true' EXIT
[ $# -gt 0 ] && kill -STOP "$@"
run() { echo "cd $out/$1 && $bench 4000 --threads $2 --fixed-pool --study $root/examples/runs/run_V.json"; }
for t in 2 1; do
  echo "## mixed (A) against sorted (B), $t thread(s), whole processes"
  farm-bench -n 11 --timeout 600 --vs "bash -c '$(run sorted $t)'" -- bash -c "$(run mixed $t)" 2>&1 | tail -4
done
echo "## each pack once more: node-steps/s at 1 thread, 2 threads"
for p in fresh mixed sorted; do
  [ -d "$out/$p" ] || continue
  a=$(cd "$out/$p" && "$bench" 4000 --threads 1 --study "$root/examples/runs/run_V.json" 2>&1 | awk '/node-steps\/s:/ {print $2}')
  b=$(cd "$out/$p" && "$bench" 4000 --threads 2 --fixed-pool --study "$root/examples/runs/run_V.json" 2>&1 | awk '/node-steps\/s:/ {print $2}')
  echo "$p: $a  $b"
done
echo "## control: independent arithmetic, seconds for a fixed amount per thread (1 thread, 2 threads)"
g++ -O2 -pthread bench/round4/control.cc -o "$out/control"
for r in 1 2 3; do echo "$("$out/control" 1) $("$out/control" 2)"; done
