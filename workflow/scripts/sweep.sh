#!/usr/bin/env bash
# One run's sweep, for workflow/Snakefile: resumes from the run's checkpoint when a previous try
# left one (killed, timed out, preempted), otherwise starts the sweep. The run folder belongs to
# the workflow, so a try that died before its first checkpoint is started over (--overwrite).
# Every try's output is also appended to RUN_DIR/sweep.log, which Snakemake does not manage (it
# removes a failed job's own log before the retry, and with it the reason the try failed).
# The run replaces this script (exec): a SIGTERM to the job's process reaches it, it writes a
# checkpoint at the step it reached and exits 75 (docs/shear.md), and the retry resumes there.
#
# A pipeline with break-up (a "breakup" post-step) is the one exception. Its runs stop, rarely,
# when a young daughter folds (about once per 1900 splits; docs/breakup.md, "Retrying a fold"),
# and a fold is a property of one trajectory: the same run from a state perturbed by 1e-9 m goes
# on. So on a blow-up (exit 3) this script keeps the stopped try's last valid state and log line
# in RUN_DIR/retries/, and goes back to the checkpoint before the last one (the run keeps it as
# checkpoint.prev.dat, --keep-previous-checkpoint: one to two intervals before the fold, so that
# the fold is not already under way there), or else the last one, or the start, with
# `--perturb SEED`, at most DYSMAL_FOLD_RETRIES times (default 3) per call; the seeds count up
# over every retry the run has had, so no trajectory repeats. Here the run is a child, and a
# SIGTERM or SIGINT to this script is passed on to it.
#   sweep.sh SHEAR PIPELINE RUN_DIR THREADS
set -euo pipefail
shear=$1 pipeline=$2 dir=$3 threads=$4
mkdir -p "$dir"
# tee ignores SIGTERM and SIGINT: at a time limit SLURM signals every process of the job, and the
# run's last words (its checkpoint's step) must still reach the log.
exec > >(trap '' TERM INT; exec tee -a "$dir/sweep.log") 2>&1
echo "# sweep.sh $(date -u +%FT%TZ) on $(hostname): $dir"

command_for_try() {  # the shear command line of the next try, in the array `cmd`
  # A committed checkpoint is kept gzipped (workflow/scripts/pack_checkpoints.py); a run folder
  # with one and no checkpoint.dat of its own (a fresh clone) resumes from it. A .gz that does
  # not decode stops the sweep: starting over would throw the committed run away.
  if [ ! -f "$dir/checkpoint.dat" ] && [ -f "$dir/checkpoint.dat.gz" ] && [ ! -f "$dir/final_state.json" ]; then
    if ! gzip -dc "$dir/checkpoint.dat.gz" > "$dir/checkpoint.dat.tmp"; then
      rm -f "$dir/checkpoint.dat.tmp"
      echo "# sweep.sh: error: $dir/checkpoint.dat.gz does not decode; not starting the run over" >&2
      exit 1
    fi
    mv "$dir/checkpoint.dat.tmp" "$dir/checkpoint.dat"
    echo "# unpacked $dir/checkpoint.dat.gz"
  fi
  if [ -f "$dir/checkpoint.dat" ] && [ ! -f "$dir/final_state.json" ]; then
    echo "# resuming $dir from its checkpoint"
    cmd=("$shear" --resume "$dir" --threads "$threads")
  else
    cmd=("$shear" --config "$pipeline" --out "$dir" --overwrite --threads "$threads")
  fi
}

if ! grep -q '"type": *"breakup"' "$pipeline"; then
  command_for_try
  exec "${cmd[@]}"
fi

max_retries=${DYSMAL_FOLD_RETRIES:-3}
log="$dir/retries/retries.csv"
attempt=0
seed_arg=()
while :; do
  command_for_try
  cmd+=(--keep-previous-checkpoint "${seed_arg[@]}")
  "${cmd[@]}" &
  pid=$!
  trap 'kill -TERM "$pid" 2>/dev/null || true' TERM
  trap 'kill -INT "$pid" 2>/dev/null || true' INT
  status=0
  # wait returns early (status > 128) when a trapped signal arrives; wait again for the run's own
  # status (it writes its checkpoint and exits 75).
  while :; do
    wait "$pid" && status=0 || status=$?
    kill -0 "$pid" 2>/dev/null || break
  done
  trap - TERM INT
  [ "$status" -ne 3 ] && exit "$status"
  if [ "$attempt" -ge "$max_retries" ]; then
    echo "# sweep.sh: blow-up again after $attempt retries in this call: giving up (exit 3)" >&2
    exit 3
  fi
  attempt=$((attempt + 1))
  mkdir -p "$dir/retries"
  [ -f "$log" ] || echo "utc,seed,resumed_from,stopped" > "$log"
  seed=$(($(wc -l < "$log")))  # one more than the retries recorded so far
  kept="$dir/retries/last_valid_state.$seed.json"
  [ -f "$dir/last_valid_state.json" ] && mv "$dir/last_valid_state.json" "$kept"
  stopped=$(grep -a "run stopped at step" "$dir/sweep.log" | tail -1 | sed 's/.*run stopped at step \([0-9]*\), t = \([0-9.e+-]*\) s.*/step \1 t \2/' || true)
  if [ -f "$dir/checkpoint.prev.dat" ]; then
    mv "$dir/checkpoint.prev.dat" "$dir/checkpoint.dat"
    from="previous checkpoint"
  else
    from=$([ -f "$dir/checkpoint.dat" ] && echo checkpoint || echo start)
  fi
  echo "$(date -u +%FT%TZ),$seed,$from,$stopped" >> "$log"
  echo "# sweep.sh: blow-up (exit 3; $stopped): retry $attempt of $max_retries from the $from with --perturb $seed (docs/breakup.md, 'Retrying a fold')" >&2
  seed_arg=(--perturb "$seed")
done
