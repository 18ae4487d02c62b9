# The workflow's cost model (workflow/scripts/edbd_cost.py): for each kind of job, its one-core
# seconds and its peak memory (MB) as constant + sum of coefficient x work, the work being what
# edbd-config reports for the job's point (src/pipeline/plan.cpp): particles N; compression N times
# the integral of the Carnahan-Starling contact value over the compression's phi range over the
# growth rate; events
# the Enskog collisions plus Brownian redraws (event-driven); particle_steps N times the steps of
# time-stepping Brownian dynamics (dynamics.method brownian-dynamics), pair_steps those times the
# Verlet-list partners per particle (set by hand from measured BD jobs: N = 256 pseudo hard spheres
# at phi = 0.1 and 0.45, inverse power law (cutoff 2.5) at phi = 0.2 (N = 108) and 0.5 (N = 500),
# each within a factor 1.6; `fit` keeps them while no such job is recorded); frame_particles frames written or read times N (times
# the ensemble for an analysis); structure the structure frames times (N + FFT grid points) (times
# the ensemble). theory:<curve> entries are single curves, theory all of them. Fitted (least
# relative error, coefficients >= 0) on the measured jobs of workflow/cost_measurements.csv
# (one-core seconds = the CPU time of the job's log; wall_s there was measured on 2 cores under
# a load of about 15, except the init jobs: the quick config's 46, recorded on 2026-12-21 for the
# growth compression at a load of about 4) by
#   /usr/bin/python3 workflow/scripts/calibrate_cost.py fit workflow/cost_measurements.csv workflow/cost_model.yaml
# A job's runtime resource is margin x its estimate, at least min_runtime_min (a cluster job also
# starts a Snakemake that parses the workflow, and a loaded node is slower; SLURM limits have
# minute resolution), times the attempt; its mem_mb margin x its memory, at least min_mem_mb.
margin: 2
min_runtime_min: 10
min_mem_mb: 200
jobs:
  analyse:
    seconds:
      constant: 3.762
      frame_particles: 3.122e-06
      structure: 0.0
    mem_mb:
      constant: 82.67
      frame_particles: 1.662e-05
    calibrated_on: 11
  equilibrate:
    seconds:
      constant: 0.0906
      events: 7.359e-07
      particle_steps: 7.5e-08
      pair_steps: 1.5e-08
    mem_mb:
      constant: 18.86
      particles: 0.0
    calibrated_on: 24
  init:
    seconds:
      constant: 0.0283
      particles: 0.0
      compression: 5.552e-06
    mem_mb:
      constant: 2.753
      particles: 0.0
    calibrated_on: 46
  produce:
    seconds:
      constant: 0.3216
      events: 1.002e-07
      particle_steps: 7.5e-08
      pair_steps: 1.5e-08
      frame_particles: 0.0
    mem_mb:
      constant: 25.06
      particles: 0.0
    calibrated_on: 28
  theory:
    seconds:
      constant: 0.04567
    mem_mb:
      constant: 1.605
    calibrated_on: 3
  theory:cooling:
    seconds:
      constant: 1.372
    mem_mb:
      constant: 27.95
    calibrated_on: 1
  theory:diffusion:
    seconds:
      constant: 0.046
    mem_mb:
      constant: 1.29
    calibrated_on: 1
  theory:free-particle:
    seconds:
      constant: 0.044
    mem_mb:
      constant: 3.14
    calibrated_on: 1
