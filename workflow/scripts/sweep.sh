#!/usr/bin/env bash
# One run's sweep, for workflow/Snakefile: resumes from the run's checkpoint when a previous try
# left one (killed, timed out, preempted), otherwise starts the sweep. The run folder belongs to
# the workflow, so a try that died before its first checkpoint is started over (--overwrite).
#   sweep.sh SHEAR PIPELINE RUN_DIR THREADS
set -euo pipefail
shear=$1 pipeline=$2 dir=$3 threads=$4
echo "# sweep.sh $(date -u +%FT%TZ) on $(hostname): $dir" >&2
if [ -f "$dir/checkpoint.dat" ] && [ ! -f "$dir/final_state.json" ]; then
  echo "# resuming $dir from its checkpoint" >&2
  exec "$shear" --resume "$dir" --threads "$threads"
fi
exec "$shear" --config "$pipeline" --out "$dir" --overwrite --threads "$threads"
