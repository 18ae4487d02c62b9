#!/usr/bin/env bash
# Snakemake 7.21's native SLURM executor (--slurm, no profile) on the local single-node SLURM
# (local_slurm.sh): the simulation chain of tests/cluster/cluster.yaml (short_run) (init, equilibrate,
# produce; each an sbatch job that runs its step with srun) gives the trajectory of a local run
# bitwise. Skips (exit 77) with one line where the daemons cannot start.
# Usage: run_cluster_native.sh <project root> <folder of the edbd programs> <output folder>
set -uo pipefail
root=$1 programs=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/cluster_common.sh"
begin_cluster_test "$root" "$out" || exit
config=$here/cluster.yaml
run=short_run/duration-200/seed-1
t0=$SECONDS

start_local_reference "$config" "$programs" "$out" "$run"
# The executor guesses the account with `sacct -u $USER` (warns without accounting) and needs USER.
USER=${USER:-$(id -un)} CI=true snakemake "$out/cluster/$run/trajectory.h5md" --slurm -j 20 --configfile $config \
  --config "results=$out/cluster" "programs=$programs" --default-resources slurm_partition=test mem_mb=2000 \
  > "$out/native.log" 2>&1 \
  || { tail -40 "$out/native.log" >&2; fail "the native --slurm executor failed"; }
wait_local_reference
submitted=$(grep -c "has been submitted with SLURM jobid" "$out/native.log")
completed=$(scontrol --oneliner show jobs | grep -c "JobState=COMPLETED")
[ "$submitted" -eq 3 ] && [ "$completed" -eq 3 ] || fail "expected 3 completed SLURM jobs, $submitted submitted, $completed completed"
/usr/bin/python3 "$here/same_trajectory.py" "$out/local/$run/trajectory.h5md" "$out/cluster/$run/trajectory.h5md" \
  || fail "the native executor's trajectory differs from the local run's"
echo "cluster test: native --slurm ran init, equilibrate and produce as 3 SLURM jobs; trajectory bitwise equal to the local run's ($((SECONDS - t0)) s)"
[ -z "$(squeue -h -o %i)" ] || fail "jobs left in the queue: $(squeue -h -o '%i %j %T' | head -3)"
stop_cluster
