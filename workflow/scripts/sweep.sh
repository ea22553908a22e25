#!/usr/bin/env bash
# One run's sweep, for workflow/Snakefile: resumes from the run's checkpoint when a previous try
# left one (killed, timed out, preempted), otherwise starts the sweep. The run folder belongs to
# the workflow, so a try that died before its first checkpoint is started over (--overwrite).
# Every try's output is also appended to RUN_DIR/sweep.log, which Snakemake does not manage (it
# removes a failed job's own log before the retry, and with it the reason the try failed).
#   sweep.sh SHEAR PIPELINE RUN_DIR THREADS
set -euo pipefail
shear=$1 pipeline=$2 dir=$3 threads=$4
mkdir -p "$dir"
exec > >(tee -a "$dir/sweep.log") 2>&1
echo "# sweep.sh $(date -u +%FT%TZ) on $(hostname): $dir"
if [ -f "$dir/checkpoint.dat" ] && [ ! -f "$dir/final_state.json" ]; then
  echo "# resuming $dir from its checkpoint"
  "$shear" --resume "$dir" --threads "$threads"
else
  "$shear" --config "$pipeline" --out "$dir" --overwrite --threads "$threads"
fi
