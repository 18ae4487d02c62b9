# Shared by the cluster tests (sourced): start and stop the local cluster (local_slurm.sh), run
# Snakemake through the SLURM profile, fail with one line.
source "$(dirname "${BASH_SOURCE[0]}")/local_slurm.sh"

fail() { echo "cluster test: $*" >&2; exit 1; }

# Starts the cluster in a new temporary folder and stops it when the test ends, however it ends;
# exits 77 (skipped) with one line where the daemons cannot start.
start_cluster() {
  local rc
  CLUSTER_TMP=$(mktemp -d /tmp/edbd-slurm.XXXXXX) || fail "no temporary folder"
  trap 'slurm_stop > /dev/null 2>&1; rm -rf "$CLUSTER_TMP"' EXIT
  trap 'exit 130' INT TERM
  slurm_start "$CLUSTER_TMP/cluster"
  rc=$?
  if [ $rc -eq 77 ]; then
    echo "cluster test: skipped: $SLURM_SKIP_REASON"
    exit 77
  fi
  [ $rc -eq 0 ] || fail "the local cluster did not start"
}

# begin_cluster_test ROOT OUT: works in the project root, empties the output folder, starts the
# cluster (or exits 77).
begin_cluster_test() {
  cd "$1" || fail "no project root $1"
  rm -rf "$2" && mkdir -p "$2" || fail "cannot make $2"
  start_cluster
}

# Stops the cluster and checks that it left nothing behind: no daemon or job step, no folder.
stop_cluster() {
  local dir=$SLURM_DIR pids=("${SLURM_PIDS[@]}") pid
  slurm_stop || fail "stopping the cluster needed SIGKILL or left jobs running"
  for pid in "${pids[@]}"; do
    if kill -0 "$pid" 2> /dev/null; then fail "daemon $pid still running"; fi
  done
  [ ! -e "$dir" ] || fail "cluster folder $dir left behind"
  trap - EXIT
  rm -rf "$CLUSTER_TMP"
  echo "cluster test: stopped munged, slurmctld and slurmd (pids ${pids[*]}); no job step or file left"
}

# Snakemake through the SLURM profile. On a real cluster the controller's latency is seconds to
# minutes and the profile's rates (5 submissions and 5 status checks per second) spare it; on the
# local cluster the test allows 20 submissions a second (a layer of jobs goes out at once), and
# CI=true makes Snakemake poll its jobs every second instead of every 10 s
# (snakemake/executors/__init__.py: sleep()). Status checks keep the profile's 5 a second: each
# is a status.py process with its SLURM commands (about 0.1 s of CPU), and SLURM keeps the node
# busy with the queued jobs while Snakemake notices the finished ones.
profile_snakemake() {
  CI=true snakemake --profile workflow/profiles/slurm --max-jobs-per-second 20 "$@"
}

# start_local_reference CONFIG PROGRAMS OUT RUN: the uninterrupted local run of RUN (a results
# path below OUT/local) in the background, its log OUT/local.log; wait_local_reference waits.
start_local_reference() {
  snakemake -j1 "$3/local/$4/trajectory.h5md" --configfile "$1" --config "results=$3/local" "programs=$2" \
    > "$3/local.log" 2>&1 &
  LOCAL_REFERENCE_PID=$!
  LOCAL_REFERENCE_LOG=$3/local.log
}
wait_local_reference() {
  wait "$LOCAL_REFERENCE_PID" || { tail -20 "$LOCAL_REFERENCE_LOG" >&2; fail "the local reference run failed"; }
}
