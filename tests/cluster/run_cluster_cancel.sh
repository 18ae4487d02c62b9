#!/usr/bin/env bash
# Ctrl-C cancels the submitted jobs: on the local single-node SLURM (local_slurm.sh), Snakemake
# runs a long production of tests/cluster/cluster.yaml through the SLURM profile; while SLURM
# runs it, SIGINT goes to Snakemake's process group (what Ctrl-C does): the job is CANCELLED,
# the queue is empty and no Snakemake process is left. Skips (exit 77) with one line where the
# daemons cannot start.
# Usage: run_cluster_cancel.sh <project root> <folder of the edbd programs> <output folder>
set -uo pipefail
root=$1 programs=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/cluster_common.sh"
begin_cluster_test "$root" "$out" || exit
t0=$SECONDS

set -m  # its own process group, with SIGINT (without job control bash ignores it in background jobs)
EDBD_SBATCH="" profile_snakemake "$out/long_run/duration-30000/seed-1/trajectory.h5md" --configfile "$here/cluster.yaml" \
  --config "results=$out" "programs=$programs" > "$out/cancel.log" 2>&1 &
workflow=$!
set +m
job=""
for _ in $(seq 1200); do
  job=$(squeue -h -n edbd-produce -t R -o %i | head -1)
  [ -n "$job" ] && break
  kill -0 $workflow 2> /dev/null || break
  sleep 0.5
done
[ -n "$job" ] || { tail -30 "$out/cancel.log" >&2; fail "the production never ran"; }
kill -INT -- "-$workflow"
wait $workflow
_slurm_wait "! kill -0 -- -$workflow" 30 || fail "Snakemake's processes live on after Ctrl-C"
_slurm_wait '[ -z "$(squeue -h -o %i)" ]' 30 || fail "jobs left in the queue after Ctrl-C: $(squeue -h -o '%i %j %T' | head -3)"
state=$(scontrol --oneliner show job "$job" | grep -o 'JobState=[A-Z_]*')
[ "$state" = JobState=CANCELLED ] || fail "job $job ended with $state, not CANCELLED"
echo "cluster test: Ctrl-C cancelled the running production $job; the queue is empty ($((SECONDS - t0)) s)"
stop_cluster
