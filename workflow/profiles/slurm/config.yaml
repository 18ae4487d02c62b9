# Snakemake 7 profile for SLURM clusters: generic --cluster submission with sbatch, a status
# command (status.py: sacct, else scontrol) so that jobs SLURM kills are seen, scancel on Ctrl-C.
# Tested on a real single-node SLURM 22.05 (tests/cluster/, README "Cluster").
#
#   export EDBD_SBATCH="--account=<account> --partition=<partition>"   # site options, may be empty
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
#
# EDBD_SBATCH comes last on the sbatch line, so a site option there wins over the profile's own.
# Each job's wall time (minutes) and memory (MB) come from its rule's `resources`: the workflow's
# cost model (workflow/cost_model.yaml: N, duration, dynamics, time steps, packing fraction), twice
# the estimate, at least 10 minutes (times the attempt on a retry); script jobs get the
# default-resources. Production runs longer than one job's wall-time limit are split with
# `segments:` in the config (each segment resumes from the checkpoint of the one before), and a
# job killed at its limit is resubmitted (restart-times) and continues from its checkpoint.
cluster: >-
  mkdir -p {RESULTS}/logs/slurm &&
  sbatch --parsable
  --job-name=edbd-{name}
  --time={resources.runtime}
  --mem={resources.mem_mb}
  --cpus-per-task={threads}
  --output={RESULTS}/logs/slurm/{name}-%j.out
  $EDBD_SBATCH
cluster-status: status.py
cluster-cancel: scancel
cluster-cancel-nargs: 500
jobs: 200
latency-wait: 60
restart-times: 2
rerun-incomplete: true
keep-going: true
printshellcmds: true
max-jobs-per-second: 5
max-status-checks-per-second: 5
# SLURM places the jobs: the ILP scheduler has nothing to optimise and starts a solver per round.
scheduler: greedy
default-resources:
  - runtime=30
  - mem_mb=2000
# Job groups: short jobs run together in one cluster job, one after another (up to `cores` at a
# time) inside its allocation. `cores` is the widest a group may be (Snakemake sums the CPUs and
# memory of the jobs it runs side by side, and adds the wall times of the layers); 2 fits every
# node. A group's members must not depend on jobs outside it that depend on other members, so
# set-up (states and theory curves, which need nothing) and the final summaries, figures and
# validation (which need every analysis) are separate groups. Wall time of a group: up to
# group-components / cores layers of its longest member.
cores: 2
groups:
  - init=setup
  - theory_point=setup
  - theory_global=setup
  - summarise=report
  - validation=report
group-components:
  - setup=12
  - report=12
