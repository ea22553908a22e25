#!/usr/bin/env bash
# The study workflow through a real SLURM (issue 10): brings up a single-node SLURM from Debian's
# packages (munged, slurmctld and slurmd on this machine, everything in a temporary directory,
# ports of its own), runs the tiny study (workflow/config/tiny.yaml: two runs, two rates) through
# Snakemake's cluster mode with sbatch, cancels one sweep job after its first checkpoint, and
# checks that
#   - the retry resumed that sweep from its checkpoint (its log says so);
#   - scancel's SIGTERM made the run write that checkpoint at the step it had reached, and the
#     retry resumed at that step;
#   - the study's summary equals, number for number, that of the same study run straight through
#     without SLURM and without a kill (the sweep is deterministic on one thread);
#   - the six figures exist;
# then stops the daemons by their pid files (also on failure) and checks none is left.
# Exit 77 (skip) when slurm-wlm, munge or snakemake is not installed.
#   tests/slurm_study.sh BUILD_DIR
# Why cluster mode and not --slurm: Snakemake 7.21's --slurm executor checks the account with
# sacctmgr, which needs slurmdbd and a database (../shared/notes/slurm-local.md); the generic
# mode runs the same rules through sbatch, with workflow/slurm/status.py for job states.
set -euo pipefail
build=$(cd "${1:?usage: slurm_study.sh BUILD_DIR}" && pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
for tool in munged slurmctld slurmd sbatch scontrol squeue scancel snakemake; do
  command -v "$tool" > /dev/null || { echo "skipped: $tool is not installed (slurm-wlm, munge, snakemake)"; exit 77; }
done
[ -r /etc/munge/munge.key ] || { echo "skipped: /etc/munge/munge.key is missing"; exit 77; }
[ "$(id -u)" -eq 0 ] || { echo "skipped: the daemons need root here"; exit 77; }

T=$(mktemp -d /tmp/dysmal-slurm.XXXXXX)
chmod 755 "$T"
host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
cleanup() {
  rc=$?
  set +e
  [ -f "$T/slurm.conf" ] && SLURM_CONF="$T/slurm.conf" scancel --quiet -u root 2> /dev/null
  pkill -f "snakemake.*$T" 2> /dev/null
  for pidfile in "$T/slurmd.pid" "$T/slurmctld.pid" "$T/munge/munged.pid"; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2> /dev/null
  done
  for pidfile in "$T/slurmd.pid" "$T/slurmctld.pid" "$T/munge/munged.pid"; do
    [ -f "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2> /dev/null; then echo "daemon $pid ($pidfile) did not stop: killing it" >&2; kill -9 "$pid"; rc=1; fi
  done
  if [ $rc -ne 0 ]; then
    echo "--- failed (rc $rc): logs in $T" >&2
    for f in "$T"/slurmctld.log "$T"/slurmd.log "$T"/snakemake.log "$T"/res/logs/*.log "$T"/joblogs/*; do
      [ -f "$f" ] && { echo "--- $f" >&2; tail -n 30 "$f" >&2; }
    done
  else
    rm -rf "$T"
  fi
  exit $rc
}
trap cleanup EXIT

echo "== munged on a private socket"
mkdir -p "$T/munge" && chown munge:munge "$T/munge" && chmod 755 "$T/munge"
runuser -u munge -- munged --socket="$T/munge/munge.socket" --pid-file="$T/munge/munged.pid" \
  --log-file="$T/munge/munged.log" --seed-file="$T/munge/munged.seed"
for _ in $(seq 50); do [ -S "$T/munge/munge.socket" ] && break; sleep 0.1; done
munge -S "$T/munge/munge.socket" -n | unmunge -S "$T/munge/munge.socket" | grep -q "STATUS: *Success"

echo "== slurmctld and slurmd on $host, ports $port and $((port + 1))"
mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
mkdir -p "$T/state" "$T/spool" "$T/joblogs"
cat > "$T/slurm.conf" << CONF
ClusterName=dysmaltest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.socket
CredType=cred/munge
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
KillWait=5
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$T/slurm.conf"
slurmctld -f "$T/slurm.conf"
slurmd -f "$T/slurm.conf"
for _ in $(seq 100); do sinfo -h -o %t 2> /dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %t | grep -q idle || { echo "the node did not come up idle" >&2; exit 1; }

echo "== the tiny study straight through, without SLURM (the reference)"
cd "$repo"
snakemake --cores 2 --quiet --config study=workflow/config/tiny.yaml results="$T/straight" shear="$build/shear" \
  --rerun-triggers mtime > "$T/straight.log" 2>&1 || { cat "$T/straight.log" >&2; exit 1; }

echo "== the tiny study through SLURM, one sweep cancelled after its first checkpoint"
timeout 400 snakemake --jobs 2 --config study=workflow/config/tiny.yaml results="$T/res" shear="$build/shear" \
  --cluster "sbatch --parsable -p main -c {threads} --mem={resources.mem_mb} -t {resources.runtime} -J smk-{rule}-{wildcards} -o $T/joblogs/%j.out" \
  --cluster-status workflow/slurm/status.py --latency-wait 10 --max-status-checks-per-second 5 \
  --rerun-triggers mtime > "$T/snakemake.log" 2>&1 &
smk=$!
victim=""
for _ in $(seq 600); do
  if [ -f "$T/res/run_V/checkpoint.dat" ]; then
    victim=$(squeue -h -n smk-sweep-run=V -t RUNNING -o %i | head -n 1)
    [ -n "$victim" ] && break
  fi
  kill -0 $smk 2> /dev/null || break
  sleep 0.1
done
[ -n "$victim" ] || { echo "never saw run V's sweep running with a checkpoint" >&2; exit 1; }
echo "cancelling job $victim (run V's sweep) at $(zcat -f "$T"/res/run_V/wall_stress.csv* | grep -c .) wall_stress rows"
scancel "$victim"
wait $smk || { echo "snakemake through SLURM failed" >&2; exit 1; }

echo "== checks"
grep -q "resuming .*run_V from its checkpoint" "$T/res/logs/sweep_V.log" || { echo "run V's retry did not resume" >&2; exit 1; }
# scancel sends SIGTERM before SIGKILL (KillWait): the run writes a checkpoint at the step it
# reached and exits 75, and the retry resumes at that step, not at the last periodic checkpoint.
stopped=$(grep -o "stopped by SIGTERM at step [0-9]*" "$T/res/run_V/sweep.log" | grep -o "[0-9]*$" || true)
[ -n "$stopped" ] || { echo "run V's sweep did not stop politely on SIGTERM (run_V/sweep.log)" >&2; exit 1; }
grep -q "resuming .*run_V at step $stopped " "$T/res/run_V/sweep.log" ||
  { echo "run V's retry did not resume at step $stopped, where SIGTERM stopped it" >&2; exit 1; }
echo "run V stopped by SIGTERM at step $stopped and resumed there"
state=$(scontrol show job -o "$victim" | grep -o "JobState=[A-Z]*")
[ "$state" = "JobState=CANCELLED" ] || { echo "job $victim ended $state, not CANCELLED" >&2; exit 1; }
jobs_run=$(grep -c "Submitted job" "$T/snakemake.log" || true)
/usr/bin/python3 - "$T/straight/study_summary.csv" "$T/res/study_summary.csv" << 'PY'
import csv, sys
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:3])
assert len(a) == len(b) == 4, (len(a), len(b))
for ra, rb in zip(a, b):
    for k in ra:
        if ra[k] != rb[k]:
            sys.exit(f"run {ra['run']} rate {ra['wall_shear_rate']}: {k} {rb[k]} after the kill, {ra[k]} straight")
print(f"study_summary.csv: 4 rows x {len(a[0])} columns identical to the straight run's")
PY
for fig in fig2a_flow_curves fig2b_dimensionless fig3_layering fig4_snapshots fig5a_deformation fig5b_nematic_order; do
  [ -s "$T/res/figures/$fig.png" ] || { echo "figure $fig.png is missing" >&2; exit 1; }
done
echo "ok: $jobs_run jobs submitted through SLURM, run V's sweep cancelled and resumed, summary as straight, 6 figures"
