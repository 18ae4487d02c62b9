#!/usr/bin/env bash
# Part of the tiny workflow through the SLURM profile on a real single-node SLURM (local_slurm.sh):
# two figures with everything they need (43 jobs of every kind: init, theory points and cooling
# curves, equilibration, production, analysis, summaries, figures; a fifth of the whole tiny
# workflow, which the local test runs). The studies' summaries (every fitted number) equal the
# local run's (the tiny workflow test's results, a CTest fixture) bitwise, the short jobs ran
# grouped (fewer sbatch submissions than jobs), every SLURM job completed and the queue ends empty.
# Skips (exit 77) with one line where the daemons cannot start.
# Usage: run_cluster_workflow.sh <project root> <folder of the edbd programs> <output folder> <local results>
set -uo pipefail
root=$1 programs=$2 out=$3 local=$4
here=$(cd "$(dirname "$0")" && pwd)
source "$here/cluster_common.sh"
begin_cluster_test "$root" "$out" || exit

figures=(fig4_07_newtonian_energies fig4_11_brownian_friction)
studies=(newtonian_thesis_rule newtonian_coulomb brownian_friction)
targets=()
for f in "${figures[@]}"; do targets+=("$out/figures/$f.png" "$out/figures/$f.pdf" "$out/figures/$f.txt"); done
for s in "${studies[@]}"; do targets+=("$out/$s/summary.csv"); done

t0=$SECONDS
# The profile asks 16000 MB for an analysis (paper scale): on a 24 GB node they would run one at
# a time; the tiny ones need little. (This list replaces the profile's set-resources.)
EDBD_SBATCH="" profile_snakemake "${targets[@]}" --set-resources analyse:mem_mb=2000 \
  --configfile config/tiny.yaml --config "results=$out" "programs=$programs" \
  > "$out/cluster-run.log" 2>&1 || { tail -40 "$out/cluster-run.log" >&2; fail "the tiny workflow's figures failed on the cluster"; }
wall=$((SECONDS - t0))

jobs=$(awk '$1 == "total" {print $2; exit}' "$out/cluster-run.log")
submissions=$(grep -c "with external jobid" "$out/cluster-run.log")
groups=$(grep -c "^Submitted group job" "$out/cluster-run.log")
slurm_jobs=$(scontrol --oneliner show jobs | grep -c "^JobId=")
completed=$(scontrol --oneliner show jobs | grep -c "JobState=COMPLETED")
[ -n "$jobs" ] || fail "no job table in the cluster run's log"
[ "$slurm_jobs" -eq "$submissions" ] || fail "SLURM knows $slurm_jobs jobs, Snakemake submitted $submissions"
[ "$completed" -eq "$slurm_jobs" ] || fail "only $completed of $slurm_jobs SLURM jobs completed: $(scontrol --oneliner show jobs | grep -v COMPLETED | head -3)"
[ "$groups" -gt 0 ] && [ "$submissions" -lt "$jobs" ] || fail "no grouping: $submissions submissions for $jobs jobs"
echo "cluster test: $jobs jobs ran in $submissions sbatch submissions ($groups of them job groups), all COMPLETED, in $wall s"

for f in "${figures[@]}"; do
  for e in png pdf txt; do [ -s "$out/figures/$f.$e" ] || fail "figure file $f.$e not made on the cluster"; done
done
for s in "${studies[@]}"; do
  [ -s "$local/$s/summary.csv" ] || fail "the local run has no summary of $s"
  cmp -s "$local/$s/summary.csv" "$out/$s/summary.csv" || fail "summary of $s differs from the local run's"
done
echo "cluster test: figures ${figures[*]} made (png, pdf, caption); the summaries of ${#studies[@]} studies bitwise equal to the local run's"

[ -z "$(squeue -h -o %i)" ] || fail "jobs left in the queue: $(squeue -h -o '%i %j %T' | head -3)"
stop_cluster
