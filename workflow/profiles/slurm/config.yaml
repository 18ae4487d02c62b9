# Snakemake 7 profile for SLURM clusters: generic --cluster submission with sbatch. (The native
# --slurm executor of Snakemake 7.19+ runs the jobs of a group one after another while sizing the
# group's wall time as if they ran in parallel: snakemake/snakemake issue 2060.)
#
#   export EDBD_SBATCH="--account=<account> --partition=<partition>"   # site options, may be empty
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
#
# Per-rule wall time (minutes) and memory (MB) come from each rule's `resources` (runtime=...)
# and the set-resources below; production runs longer than one job's wall-time limit are split
# with `segments:` in the config (each segment resumes from the checkpoint of the one before).
cluster: >-
  mkdir -p results/logs/slurm &&
  sbatch --parsable $EDBD_SBATCH
  --job-name=edbd-{rule}
  --time={resources.runtime}
  --mem={resources.mem_mb}
  --cpus-per-task={threads}
  --output=results/logs/slurm/{rule}-%j.out
cluster-cancel: scancel
jobs: 200
latency-wait: 120
restart-times: 2
rerun-incomplete: true
keep-going: true
printshellcmds: true
max-jobs-per-second: 5
default-resources:
  - runtime=30
  - mem_mb=2000
set-resources:
  - equilibrate:runtime=480
  - produce:runtime=720
  - produce_segment:runtime=720
  - analyse:runtime=60
  - analyse:mem_mb=16000
# Short jobs (theory curves, state set-up, summaries) run together, up to 50 per cluster job.
groups:
  - theory_point=short
  - theory_global=short
  - summarise=short
  - init=short
group-components:
  - short=50
