# A quick init -> equilibrate -> produce chain (README command 1): 500 rough Brownian spheres.
# Every parameter not given here keeps its documented default (edbd-init --print-config).
system:
  n_particles: 500
  packing_fraction: 0.3
dynamics:
  mode: brownian
  rule: coulomb
  friction: 0.5
equilibrate:
  max_time: 500
  check_interval: 10
produce:
  duration: 100
run:
  seed: 2026
  progress_interval_s: 5
