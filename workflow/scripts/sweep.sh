#!/usr/bin/env bash
# One run's sweep, for workflow/Snakefile: resumes from the run's checkpoint when a previous try
# left one (killed, timed out, preempted), otherwise starts the sweep. The run folder belongs to
# the workflow, so a try that died before its first checkpoint is started over (--overwrite).
# Every try's output is also appended to RUN_DIR/sweep.log, which Snakemake does not manage (it
# removes a failed job's own log before the retry, and with it the reason the try failed).
# The run replaces this script (exec): a SIGTERM to the job's process reaches it, it writes a
# checkpoint at the step it reached and exits 75 (docs/shear.md), and the retry resumes there.
#   sweep.sh SHEAR PIPELINE RUN_DIR THREADS
set -euo pipefail
shear=$1 pipeline=$2 dir=$3 threads=$4
mkdir -p "$dir"
# tee ignores SIGTERM and SIGINT: at a time limit SLURM signals every process of the job, and the
# run's last words (its checkpoint's step) must still reach the log.
exec > >(trap '' TERM INT; exec tee -a "$dir/sweep.log") 2>&1
echo "# sweep.sh $(date -u +%FT%TZ) on $(hostname): $dir"
if [ -f "$dir/checkpoint.dat" ] && [ ! -f "$dir/final_state.json" ]; then
  echo "# resuming $dir from its checkpoint"
  exec "$shear" --resume "$dir" --threads "$threads"
else
  exec "$shear" --config "$pipeline" --out "$dir" --overwrite --threads "$threads"
fi
