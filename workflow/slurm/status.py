#!/usr/bin/python3
"""Snakemake --cluster-status for SLURM without accounting (no sacct): prints running, success
or failed for a job id, from scontrol (or squeue). A job that SLURM no longer knows (gone after
MinJobAge) is reported as success: Snakemake then checks the job's outputs itself and fails the
job if they are missing, so an unknown job cannot pass as done."""
import subprocess
import sys

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED", "RESIZING", "SIGNALING",
           "STAGE_OUT", "REQUEUE_HOLD", "REQUEUE_FED", "RESV_DEL_HOLD", "STOPPED"}
FAILED = {"FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "OUT_OF_MEMORY", "BOOT_FAIL", "DEADLINE",
          "REVOKED", "SPECIAL_EXIT"}


def state_of(job):
    out = subprocess.run(["scontrol", "show", "job", "-o", job], capture_output=True, text=True)
    if out.returncode == 0:
        for field in out.stdout.split():
            if field.startswith("JobState="):
                return field.split("=", 1)[1]
    out = subprocess.run(["squeue", "-h", "-j", job, "-o", "%T"], capture_output=True, text=True)
    return out.stdout.strip() if out.returncode == 0 and out.stdout.strip() else None


def main():
    job = sys.argv[1].split(";")[0]  # Snakemake passes what sbatch printed (--parsable: id[;cluster])
    state = state_of(job)
    if state is None or state == "COMPLETED":
        print("success")
    elif state in FAILED:
        print("failed")
    else:  # RUNNING and its kind; a state this list does not know is taken as still going
        print("running")


if __name__ == "__main__":
    main()
