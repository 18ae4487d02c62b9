#!/usr/bin/python3
"""Snakemake cluster-status command for SLURM: prints running, success or failed for one job.

    status.py JOBID        (the first line of `sbatch --parsable`: JOBID or JOBID;CLUSTER)

Asks sacct where accounting exists, else scontrol (the controller keeps a finished job for
MinJobAge, 300 s by default, far longer than Snakemake's status interval). A job that SLURM ends
itself (wall-time limit, memory, node failure, cancellation, preemption) never reaches the end
of its job script, so without this command Snakemake would wait for it for ever; these states are
reported as failed, and Snakemake resubmits the job (restart-times) or gives up on it.
"""
import subprocess
import sys
import time

RUNNING = {
    "PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED", "REQUEUE_FED",
    "REQUEUE_HOLD", "RESV_DEL_HOLD", "RESIZING", "SIGNALING", "STAGE_OUT", "STOPPED",
}
SUCCESS = {"COMPLETED"}
FAILED = {
    "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL", "CANCELLED", "FAILED", "PREEMPTED", "BOOT_FAIL",
    "DEADLINE", "REVOKED", "SPECIAL_EXIT",
}


def status_of(state):
    """Snakemake's word for a SLURM job state ("CANCELLED by 0" counts as CANCELLED)."""
    state = state.split()[0].rstrip("+") if state.strip() else ""
    if state in RUNNING:
        return "running"
    if state in SUCCESS:
        return "success"
    if state in FAILED:
        return "failed"
    raise ValueError(f"unknown SLURM job state {state!r}")


def run(command):
    """Exit status, output and errors of a SLURM command; a command that hangs counts as failed."""
    try:
        p = subprocess.run(command, capture_output=True, text=True, timeout=20)
    except subprocess.TimeoutExpired:
        return 1, "", "timed out"
    return p.returncode, p.stdout, p.stderr


def sacct_state(jobid):
    """The allocation's state from accounting, or None without accounting or record."""
    code, out, _ = run(["sacct", "--noheader", "--parsable2", "--allocations", "--format=State", f"--jobs={jobid}"])
    lines = [line for line in out.splitlines() if line.strip()]
    return lines[0] if code == 0 and lines else None


def scontrol_state(jobid):
    """The state the controller holds, "" for a job it does not know, None when unreachable."""
    code, out, err = run(["scontrol", "--oneliner", "show", "job", jobid])
    if code != 0:
        return "" if "Invalid job id" in err else None
    for field in out.split():
        if field.startswith("JobState="):
            return field[len("JobState="):]
    return None


def main(argv):
    if len(argv) != 2:
        sys.exit("usage: status.py JOBID")
    jobid = argv[1].split(";")[0].strip()
    for attempt in range(3):
        state = sacct_state(jobid)
        if state is None:
            state = scontrol_state(jobid)
        if state == "":
            print(f"status.py: job {jobid} unknown to sacct and scontrol: taken as failed", file=sys.stderr)
            print("failed")
            return
        if state is not None:
            try:
                print(status_of(state))
            except ValueError as error:
                print(f"status.py: job {jobid}: {error}: taken as failed", file=sys.stderr)
                print("failed")
            return
        time.sleep(1)
    # The controller did not answer (busy or restarting): ask again at the next status check.
    print(f"status.py: no answer from SLURM about job {jobid}; asking again later", file=sys.stderr)
    print("running")


if __name__ == "__main__":
    main(sys.argv)
