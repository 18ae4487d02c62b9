# edbd workflow: the tiny CI configuration (`snakemake -j2 --configfile config/tiny.yaml`, a few
# minutes on 2 cores): every study and figure of config/config.yaml with 108 spheres, fewer points
# and very short runs. Only for checking that the workflow works; the numbers are noisy. Schema and meaning of each field:
# workflow/schemas/config.schema.yaml. edbd parameters ("section.key") are documented by
# `build/src/tools/edbd-init --print-config`. Adding a value to a `vary` list, or a study, runs only
# the new branch; changing a parameter reruns exactly the jobs that depend on it.
programs: build/src/tools
ensemble: 2
seed: 1
segments: 1
reference: analysis/reference

defaults:
  system.n_particles: 108
  init.method: compress
  equilibrate.max_time: 2000
  equilibrate.check_interval: 20
  produce.n_origins: 4
  produce.frames_per_decade: 10
  analyse.fft_grid: 64  # the default; 128 made S(k) 95% of every analysis (4.4 of 4.8 s CPU for 108 spheres)
  run.progress_interval_s: 60
  run.checkpoint_interval_s: 300

studies:
  # Fig. 4.1: free particles (phi -> 0) and the thesis's phi = 0.05.
  free_particle:
    ensemble: 8
    parameters: {system.radius: 0.5, dynamics.rule: smooth, produce.duration: 200, produce.n_origins: 20, produce.observable_interval: 4}
    vary: {system.packing_fraction: [0.001, 0.05]}
  # Lange's standard system (radius 0.5, dt_t = 0.01), smooth: Figs. 4.2-4.4, 4.16-4.20 and Z(phi).
  smooth_phi_series:
    parameters: {system.radius: 0.5, dynamics.rule: smooth, produce.duration: 50, produce.observable_interval: 1}
    vary: {system.packing_fraction: [0.1, 0.3, 0.45]}
  # The same with Coulomb friction mu = 0.5: how roughness changes D_t and D_r (Figs. 4.16-4.20).
  rough_phi_series:
    parameters: {system.radius: 0.5, dynamics.rule: coulomb, dynamics.friction: 0.5, produce.duration: 50, produce.observable_interval: 1}
    vary: {system.packing_fraction: [0.1, 0.3, 0.45]}
  # Time-stepping Brownian dynamics (src/bd) of pseudo hard spheres from the smooth series' state (Fig. 4.16).
  bd_pseudo_hard_sphere:
    parameters: {system.radius: 0.5, dynamics.rule: smooth, dynamics.method: brownian-dynamics, dynamics.bd_time_step: 0.002, produce.duration: 50, produce.observable_interval: 1}
    vary: {system.packing_fraction: [0.1]}
  # Tomilov et al.'s model (inverse power law n = 12) simulated here in their units (config/config.yaml).
  tomilov_soft_spheres:
    parameters:
      system.radius: 3.0e-7
      dynamics.dt_t: 1.434e-12
      dynamics.dt_r: 4.302e-13
      dynamics.method: brownian-dynamics
      dynamics.bd_potential: inverse-power-law
      dynamics.bd_exponent: 12
      dynamics.bd_time_step: 5.0e-5
      equilibrate.dynamics: production
      equilibrate.max_time: 20.0
      equilibrate.check_interval: 0.25
      equilibrate.min_msd_sigma2: 1.0
      produce.duration: 0.5
      produce.observable_interval: 0.025
    vary: {system.packing_fraction: [0.2]}
  # Newtonian friction series at phi = 0.494, initial kT = 1/3 (Figs. 4.7-4.10): the thesis's rule ...
  newtonian_thesis_rule:
    parameters: &newtonian
      system.radius: 1.0
      system.packing_fraction: 0.494
      system.kT: 0.3333333333333333
      dynamics.mode: newtonian
      dynamics.rule: thesis-coulomb
      produce.duration: 10
      produce.observable_interval: 0.1
    vary: {dynamics.friction: [0, 0.5]}
  # ... and the correct Coulomb rule (e_n = 1, beta_0 = 1).
  newtonian_coulomb:
    parameters: {<<: *newtonian, dynamics.rule: coulomb}
    vary: {dynamics.friction: [0, 0.5]}
  # Brownian rough spheres, the thesis's standard system (Fig. 4.11).
  brownian_friction:
    parameters: {system.radius: 1.0, system.packing_fraction: 0.494, dynamics.rule: coulomb, produce.duration: 20, produce.observable_interval: 0.4}
    vary: {dynamics.friction: [0, 0.5]}
  # Energy-conserving rules: smooth limit g' = 0 and genuinely rough (Figs. 4.12-4.15).
  energy_conserving_newtonian:
    parameters: {<<: *newtonian, dynamics.rule: energy-conserving}
    vary: {dynamics.impulse_angle: [0, 0.45]}
  energy_conserving_brownian:
    parameters: {system.radius: 1.0, system.packing_fraction: 0.494, dynamics.rule: energy-conserving, produce.duration: 20, produce.observable_interval: 0.4}
    vary: {dynamics.impulse_angle: [0, 0.45]}
  # Radius and time-step independence at phi = 0.3 (Fig. 4.21): durations in units of tau_t = a^2/D_t.
  radius_independence:
    parameters: {system.packing_fraction: 0.3, dynamics.rule: smooth}
    points:
      - {system.radius: 0.5, produce.duration: 20, produce.observable_interval: 0.4}
      - {system.radius: 1.0, produce.duration: 80, produce.observable_interval: 1.6}
      - {system.radius: 2.0, produce.duration: 320, produce.observable_interval: 6.4}
  timestep_independence:
    parameters: {system.packing_fraction: 0.3, system.radius: 0.5, dynamics.rule: smooth}
    points:
      - {dynamics.dt_t: 0.005, dynamics.dt_r: 0.0015, produce.duration: 40, produce.observable_interval: 0.8}
      - {dynamics.dt_t: 0.01, dynamics.dt_r: 0.003, produce.duration: 20, produce.observable_interval: 0.4}
      - {dynamics.dt_t: 0.02, dynamics.dt_r: 0.006, produce.duration: 10, produce.observable_interval: 0.2}
