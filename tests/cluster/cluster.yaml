# The cluster tests' runs (tests/cluster/run_cluster_*.sh): smooth systems of 108 spheres at
# phi = 0.3. `long_run` is the production that the wall-time and Ctrl-C tests stop
# (about 55 s of CPU for 1.6e7 events, longer than SLURM's 30 s between limit checks); `short_run`
# (the native executor's test) shares its equilibrated states. Checkpoints only at SIGTERM (the
# periodic interval is longer than the run), so a retry can only continue from the checkpoint
# written when SLURM stopped the job.
programs: build/src/tools
ensemble: 1
seed: 1
segments: 1
reference: analysis/reference

defaults:
  system.n_particles: 108
  system.radius: 0.5
  system.packing_fraction: 0.3
  init.method: compress
  equilibrate.max_time: 2000
  equilibrate.check_interval: 20
  dynamics.rule: smooth
  produce.n_origins: 4
  produce.frames_per_decade: 10
  produce.observable_interval: 1
  run.progress_interval_s: 5
  run.checkpoint_interval_s: 3600

studies:
  long_run:
    parameters: {produce.observable_interval: 75}  # 400 frames, not 30000 (the bitwise comparison reads them all)
    points:
      - {produce.duration: 30000}
  short_run:
    points:
      - {produce.duration: 200}
