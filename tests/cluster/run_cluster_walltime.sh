#!/usr/bin/env bash
# Jobs that SLURM ends are seen, retried and continued. On the local single-node SLURM
# (local_slurm.sh), through the SLURM profile, with tests/cluster/cluster.yaml: a production's
# wall-time limit is made shorter than its run while it runs (scontrol: SLURM limits have minute
# resolution, and it enforces them every 30 s): SLURM stops it (SIGTERM, then SIGKILL after
# KillWait), the program writes its checkpoint (its retry's log says where it continues), the status command reports TIMEOUT as failed,
# the profile's restart-times resubmits it, --restart continues the checkpoint, and the
# trajectory equals an uninterrupted local run's bitwise.
# Skips (exit 77) with one line where the daemons cannot start.
# Usage: run_cluster_walltime.sh <project root> <folder of the edbd programs> <output folder>
set -uo pipefail
root=$1 programs=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/cluster_common.sh"
begin_cluster_test "$root" "$out" || exit
config=$here/cluster.yaml
run=long_run/duration-30000/seed-1
t0=$SECONDS

# The uninterrupted reference, locally, beside the cluster run.
start_local_reference "$config" "$programs" "$out" "$run"

EDBD_SBATCH="" profile_snakemake "$out/cluster/$run/trajectory.h5md" --configfile $config \
  --config "results=$out/cluster" "programs=$programs" > "$out/cluster-run.log" 2>&1 &
workflow=$!

# Wait for the production program to start, then take its wall time away.
job=""
for _ in $(seq 600); do
  job=$(squeue -h -n edbd-produce -t R -o %i | head -1)
  [ -n "$job" ] && [ -e "$out/cluster/logs/$run/produce-1.log" ] && break  # the program has started
  kill -0 $workflow 2> /dev/null || break
  sleep 0.5
done
[ -n "$job" ] || { tail -30 "$out/cluster-run.log" >&2; fail "the production never ran on the cluster"; }
scontrol update JobId="$job" TimeLimit=0 || fail "scontrol cannot shorten the limit of job $job"
echo "cluster test: production job $job runs; its wall-time limit is now shorter than its run"

wait $workflow || { tail -40 "$out/cluster-run.log" >&2; fail "the workflow failed after the wall-time kill"; }
wait_local_reference

state=$(scontrol --oneliner show job "$job" | grep -o 'JobState=[A-Z_]*')
[ "$state" = JobState=TIMEOUT ] || fail "job $job ended with $state, not TIMEOUT"
# SLURM signals the job's shells too, so the program's own line about its checkpoint is in the
# first attempt's log only until the retry replaces it; the retry's log says what it continued.
continued=$(grep -o ': continuing .*checkpoint.h5 at time [0-9.e+]*' "$out/cluster/logs/$run/produce-1.log")
[ -n "$continued" ] || { cat "$out/cluster/logs/$run/produce-1.log" >&2; fail "the retry did not continue the checkpoint written at SIGTERM"; }
productions=$(scontrol --oneliner show jobs | grep -c "JobName=edbd-produce ")
retry=$(scontrol --oneliner show jobs | grep "JobName=edbd-produce " | grep -v "JobId=$job " | grep -o 'JobId=[0-9]*' | tail -1)
[ "$productions" -eq 2 ] || fail "expected 2 production jobs (the killed one and its retry), SLURM has $productions"
scontrol --oneliner show job "${retry#JobId=}" | grep -q JobState=COMPLETED || fail "the retry ${retry#JobId=} did not complete"
# The progress line at the end counts the events of this process only: the retry's are fewer
# than the uninterrupted run's if (and only if) it continued the checkpoint.
events() { grep -o ': done, .*, [0-9]* events' "$1" | grep -o '[0-9]* events$' | grep -o '[0-9]*'; }
all=$(events "$out/local/logs/$run/produce-1.log") rest=$(events "$out/cluster/logs/$run/produce-1.log")
[ -n "$all" ] && [ -n "$rest" ] || fail "no final progress line in the production logs"
[ "$rest" -lt "$all" ] || fail "the retry ran all $rest events again instead of continuing the checkpoint"
echo "cluster test: SLURM stopped job $job (TIMEOUT); the retry ${retry#JobId=} continued its checkpoint (${continued##* at }, $rest of $all events)"

/usr/bin/python3 "$here/same_trajectory.py" "$out/local/$run/trajectory.h5md" "$out/cluster/$run/trajectory.h5md" \
  || fail "the restarted trajectory differs from the uninterrupted one"
echo "cluster test: the trajectory equals the uninterrupted local run's bitwise ($((SECONDS - t0)) s)"

stop_cluster
