# edbd workflow: the quick default configuration (`snakemake -j2`, about 14 minutes on 2 cores).
# About 0.44 CPU hours of edbd jobs by the cost model (workflow/cost_model.yaml), production 0.32 h,
# 0.12 h of it the time-stepping Brownian dynamics studies (before them a full run measured 730 CPU s);
# the model was fitted on 90 of its 269 event-driven jobs (484 CPU s measured).
# Small ensembles and short runs of every study of the thesis's chapter 4; config/paper.yaml has the
# paper-scale version, config/tiny.yaml the few-minute CI version. Schema and meaning of each field:
# workflow/schemas/config.schema.yaml. edbd parameters ("section.key") are documented by
# `build/src/tools/edbd-init --print-config`. Adding a value to a `vary` list, or a study, runs only
# the new branch; changing a parameter reruns exactly the jobs that depend on it.
programs: build/src/tools
ensemble: 2
seed: 1
segments: 1
reference: analysis/reference

defaults:
  system.n_particles: 500
  init.method: compress
  equilibrate.max_time: 2000
  equilibrate.check_interval: 20
  produce.n_origins: 4
  produce.frames_per_decade: 10
  analyse.fft_grid: 128
  run.progress_interval_s: 60
  run.checkpoint_interval_s: 300

studies:
  # Fig. 4.1: free particles (phi -> 0) and the thesis's phi = 0.05.
  free_particle:
    ensemble: 8
    parameters: {system.radius: 0.5, dynamics.rule: smooth, produce.duration: 500, produce.n_origins: 20, produce.observable_interval: 10}
    vary: {system.packing_fraction: [0.001, 0.05]}
  # Lange's standard system (radius 0.5, dt_t = 0.01), smooth: Figs. 4.2-4.4, 4.16-4.20 and Z(phi).
  smooth_phi_series:
    parameters: {system.radius: 0.5, dynamics.rule: smooth, produce.duration: 500, produce.observable_interval: 10}
    vary: {system.packing_fraction: [0.03, 0.1, 0.2, 0.29, 0.4, 0.45, 0.494]}
  # The same with Coulomb friction mu = 0.5: how roughness changes D_t and D_r (Figs. 4.16-4.20).
  rough_phi_series:
    parameters: {system.radius: 0.5, dynamics.rule: coulomb, dynamics.friction: 0.5, produce.duration: 500, produce.observable_interval: 10}
    vary: {system.packing_fraction: [0.03, 0.1, 0.2, 0.29, 0.4, 0.45, 0.494]}
  # Time-stepping Brownian dynamics (src/bd, docs/physics.md sec. 8) of pseudo hard spheres (Mie 50/49,
  # radii = half the B_2 diameter, so phi is phi_eff) along the smooth series, from the same
  # equilibrated states: the independent reference of Fig. 4.16 (dt = 1e-5 sigma^2/D_0).
  bd_pseudo_hard_sphere:
    parameters: {system.radius: 0.5, dynamics.rule: smooth, dynamics.method: brownian-dynamics, dynamics.bd_time_step: 0.002, produce.duration: 500, produce.observable_interval: 10}
    vary: {system.packing_fraction: [0.03, 0.1, 0.2, 0.29, 0.4, 0.45, 0.494]}
  # Tomilov et al.'s model (J. Chem. Phys. 137, 014503 (2012)), simulated here by the same engine in
  # their units (m, s; kT = m = 1): radius 3e-7 m, D_0 = kT dt_t/(2m) = 7.17e-13 m^2/s (dt_r = 0.3 dt_t),
  # inverse power law n = 12 with sigma = 2a, epsilon = kT, cut at 2.5 sigma (ASSUMPTIONS: their sigma,
  # epsilon and cutoff are not known here); dt = 1e-4 sigma^2/D_0, runs of 10 sigma^2/D_0.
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
      produce.duration: 5.0
      produce.observable_interval: 0.1
    vary: {system.packing_fraction: [0.001, 0.2, 0.5]}
  # Newtonian friction series at phi = 0.494, initial kT = 1/3 (Figs. 4.7-4.10): the thesis's rule ...
  newtonian_thesis_rule:
    parameters: &newtonian
      system.radius: 1.0
      system.packing_fraction: 0.494
      system.kT: 0.3333333333333333
      dynamics.mode: newtonian
      dynamics.rule: thesis-coulomb
      produce.duration: 100
      produce.observable_interval: 1
    vary: {dynamics.friction: [0, 0.01, 0.02, 0.1, 0.5]}
  # ... and the correct Coulomb rule (e_n = 1, beta_0 = 1).
  newtonian_coulomb:
    parameters: {<<: *newtonian, dynamics.rule: coulomb}
    vary: {dynamics.friction: [0, 0.01, 0.02, 0.1, 0.5]}
  # Brownian rough spheres, the thesis's standard system (Fig. 4.11).
  brownian_friction:
    parameters: {system.radius: 1.0, system.packing_fraction: 0.494, dynamics.rule: coulomb, produce.duration: 200, produce.observable_interval: 4}
    vary: {dynamics.friction: [0, 0.1, 0.5]}
  # Energy-conserving rules: smooth limit g' = 0 and genuinely rough (Figs. 4.12-4.15).
  energy_conserving_newtonian:
    parameters: {<<: *newtonian, dynamics.rule: energy-conserving}
    vary: {dynamics.impulse_angle: [0, 0.25, 0.45]}
  energy_conserving_brownian:
    parameters: {system.radius: 1.0, system.packing_fraction: 0.494, dynamics.rule: energy-conserving, produce.duration: 200, produce.observable_interval: 4}
    vary: {dynamics.impulse_angle: [0, 0.25, 0.45]}
  # Radius and time-step independence at phi = 0.3 (Fig. 4.21): durations in units of tau_t = a^2/D_t.
  radius_independence:
    parameters: {system.packing_fraction: 0.3, dynamics.rule: smooth}
    points:
      - {system.radius: 0.5, produce.duration: 200, produce.observable_interval: 4}
      - {system.radius: 1.0, produce.duration: 800, produce.observable_interval: 16}
      - {system.radius: 2.0, produce.duration: 3200, produce.observable_interval: 64}
  timestep_independence:
    parameters: {system.packing_fraction: 0.3, system.radius: 0.5, dynamics.rule: smooth}
    points:
      - {dynamics.dt_t: 0.005, dynamics.dt_r: 0.0015, produce.duration: 400, produce.observable_interval: 8}
      - {dynamics.dt_t: 0.01, dynamics.dt_r: 0.003, produce.duration: 200, produce.observable_interval: 4}
      - {dynamics.dt_t: 0.02, dynamics.dt_r: 0.006, produce.duration: 100, produce.observable_interval: 2}
