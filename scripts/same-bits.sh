#!/usr/bin/env bash
# Do two builds of `shear` give the same bits? Runs the study's run V pipeline (its relaxed state,
# redistribution every step, the film law) for STEPS steps at 116 1/s with each binary and compares
# every file written (the log and the run's own pipeline.json excepted, which hold times and paths;
# of a checkpoint, whose layout carries a format version, the state it holds).
# Usage: scripts/same-bits.sh OLD_SHEAR NEW_SHEAR [STEPS=5000] [THREADS=1]
# Exit 0 and "same bits" when every file is byte-identical; 1 and the files that differ otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
old=$(readlink -f "$1") new=$(readlink -f "$2") steps=${3:-5000} threads=${4:-1}
state=$(readlink -f workflow/results/top_decade/relax_V/relaxed_state.json.gz)
[ -f "$state" ] || { echo "same-bits: $state is missing (git checkout it)" >&2; exit 2; }
work=$(mktemp -d /tmp/same-bits.XXXXXX)
/usr/bin/python3 - "$state" "$steps" "$work/pipeline.json" <<'PY'
import json, sys
state, steps, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
d = json.load(open("workflow/results/top_decade/pipelines/run_V_sweep.json"))
d["scene"]["state"] = state
d["protocol"].update(rates=[116.0], holds=[steps * 1e-6], transient=0.25, checkpoint_every=steps * 0.5e-6)
d["observables"] = [o for o in d["observables"] if o["type"] != "snapshots"]
d["threads"] = 1
json.dump(d, open(out, "w"), indent=1)
PY
for which in old new; do
  bin=$old; [ $which = new ] && bin=$new
  "$bin" --config "$work/pipeline.json" --out "$work/$which" --threads "$threads" > "$work/$which.log" 2>&1 ||
    { echo "same-bits: the $which binary failed (log: $work/$which.log)" >&2; exit 2; }
done
differ=0
for f in $(cd "$work/old" && find . -type f | sort); do
  case $f in ./pipeline.json | *.log) continue ;; esac
  case $f in
    *checkpoint*.dat)  # its layout has a format version; the state in it must be the same bits
      /usr/bin/python3 - "$work/old/$f" "$work/new/$f" <<'PY' || { echo "differs: $f (its state)"; differ=1; }
import json, sys
a, b = (json.loads(open(p, "rb").read().split(b"\n", 1)[1]) for p in sys.argv[1:])
sys.exit(0 if a["state"] == b["state"] and a["pipeline_hash"] == b["pipeline_hash"] else 1)
PY
      continue ;;
  esac
  cmp -s "$work/old/$f" "$work/new/$f" || { echo "differs: $f"; differ=1; }
done
[ $differ = 0 ] && echo "same bits: $(cd "$work/old" && find . -type f | wc -l) files, $steps steps, $threads thread(s) ($work)"
exit $differ
