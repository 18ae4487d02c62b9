# The seed thesis's own quoted results, copied from docs/references.md section 4.
# Numbers are exactly as printed there; nothing here is estimated, rounded or read off a figure.
# Schema: SCHEMA.md in this folder. Condition keys are the simulation config keys
# (edbd-init --print-config): n_particles, packing_fraction, radius, mass, kT, mode, rule, friction,
# dt_t, dt_r, thesis_cutoff_angle.
schema_version: 1
source:
  key: "Thesis 2019"
  citation: "Diploma thesis, Konstanz (2019): the project's seed thesis (event-driven Newtonian and Brownian dynamics of rough hard spheres)"
  doi: null
  arxiv: null
  url: null
system: >-
  Event-driven (Brownian and Newtonian) dynamics of monodisperse hard spheres in a cubic periodic box,
  smooth and rough (the thesis's Coulomb-type rule, reproduced by the project's rule
  thesis-coulomb, see docs/physics.md sec. 3). Brownian mode redraws velocities every dt_t and spins
  every dt_r.
units: "thesis units: m = 1, kT = 1 (Newtonian cooling runs: initial kT = 1/3); lengths in the units of the radius given in the conditions"

scalars:
  # ---- sec. 4.1.1: free limit
  - id: free_D_t
    quantity: translational_diffusion_free
    value: 0.005
    uncertainty: null
    units: "length^2/time (thesis units, m = 1, kT = 1)"
    conditions: {n_particles: 1372, radius: 0.5, packing_fraction: 0.05, dt_t: 0.01, mode: brownian, mass: 1.0, kT: 1.0}
    how_obtained: "theory value kT dt_t/(2 m) quoted in the thesis sec. 4.1.1 (free limit)"

  # ---- sec. 4.1.2: near freezing, smooth Brownian spheres
  - id: freezing_D_t_long
    quantity: D_t_long
    value: 1.5e-4
    uncertainty: 7.1e-7
    units: "length^2/time (thesis units, m = 1, kT = 1)"
    conditions: &freezing_smooth {n_particles: 1372, radius: 0.5, packing_fraction: 0.494, dt_t: 0.01, mode: brownian, rule: smooth, mass: 1.0, kT: 1.0}
    how_obtained: "quoted in the thesis sec. 4.1.2, as printed (long-time slope of the MSD)"
    note: >-
      Section 4.3.1 prints the same quantity inconsistently as "0.0015 +- 0.007e-4" and a short-time
      value as "0.0001"; these are likely typos and are not used. The sec. 4.1.2 printing is kept.
      The kind of uncertainty (standard error, fit error) is not stated.
  - id: freezing_D_t_long_over_D0
    quantity: D_t_long_over_D0
    value: 0.03
    uncertainty: null
    units: "dimensionless, D_t_long / D_0 with D_0 = kT dt_t/(2 m) = 0.005"
    conditions: *freezing_smooth
    how_obtained: "quoted in the thesis sec. 4.1.2, as printed"
  - id: freezing_S_k_peak
    quantity: S_k_peak_k_sigma
    value: 7.0
    uncertainty: null
    approximate: true
    units: "dimensionless, k sigma with sigma = 2 radius = 1"
    conditions: *freezing_smooth
    how_obtained: "quoted in the thesis sec. 4.1.2 as 'k sigma ~ 7' (approximate, as printed)"

  # ---- sec. 4.3.1: Brownian rough spheres, mu = 0 ... 0.5
  - id: brownian_rough_D_r
    quantity: D_r
    value: 0.0038
    uncertainty: 5.9e-6
    units: "1/time (thesis units, m = 1, kT = 1)"
    conditions: &brownian_rough {n_particles: 1372, radius: 1.0, packing_fraction: 0.494, dt_t: 0.01, dt_r: 0.003, mode: brownian, rule: thesis-coulomb, friction: {min: 0.0, max: 0.5}, mass: 1.0, kT: 1.0}
    how_obtained: "quoted in the thesis sec. 4.3.1, as printed (from the decay of <P_2>)"
    note: >-
      One value for all frictions mu = 0 ... 0.5 (the thesis found no friction dependence). friction is
      the thesis's nominal mu; its rule effectively used 0.4 mu (docs/physics.md sec. 3).
  - id: brownian_rough_D_r_free
    quantity: rotational_diffusion_free
    value: 0.00375
    uncertainty: null
    units: "1/time (thesis units, m = 1, kT = 1)"
    conditions: *brownian_rough
    how_obtained: "theory value kT dt_r/(2 I), I = 0.4 m radius^2, quoted in the thesis sec. 4.3.1"
  - id: brownian_rough_E_tr
    quantity: translational_energy
    value: 1.5
    uncertainty: null
    units: "kT per particle, <m v^2/2>"
    conditions: *brownian_rough
    how_obtained: "quoted in the thesis sec. 4.3.1, as printed (<E_tr> = <E_rot> = 1.5)"
  - id: brownian_rough_E_rot
    quantity: rotational_energy
    value: 1.5
    uncertainty: null
    units: "kT per particle, <I w^2/2>"
    conditions: *brownian_rough
    how_obtained: "quoted in the thesis sec. 4.3.1, as printed (<E_tr> = <E_rot> = 1.5)"

  # ---- sec. 4.3.1: Newtonian rough spheres with the thesis's rule (cooling runs)
  # Energies fitted by 0.5 exp(-a t); rates given as magnitudes. thesis_cutoff_angle = 0.8 pi.
  - id: newtonian_mu001_a_rot
    quantity: energy_decay_rate_rotational
    value: 0.056
    uncertainty: 1.63e-4
    units: "1/time (thesis units, m = 1); a in <E_rot>(t) = 0.5 exp(-a t)"
    conditions: &newtonian_mu001 {packing_fraction: 0.494, mode: newtonian, rule: thesis-coulomb, friction: 0.01, thesis_cutoff_angle: 2.5132741228718345, kT: 0.3333333333333333}
    how_obtained: "quoted in the thesis sec. 4.3.1, as printed: fit of the rotational energy by 0.5 exp(-a t), sign given as a magnitude"
    note: "kT is the initial temperature 1/3; the thesis's velocity normalisation gave an initial <E> = 0.5."
  - id: newtonian_mu001_a_tr
    quantity: energy_decay_rate_translational
    value: 0.024
    uncertainty: 4.11e-5
    units: "1/time (thesis units, m = 1); a in <E_tr>(t) = 0.5 exp(-a t)"
    conditions: *newtonian_mu001
    how_obtained: "quoted in the thesis sec. 4.3.1, as printed: fit of the translational energy by 0.5 exp(-a t), sign given as a magnitude"
    note: "kT is the initial temperature 1/3; the decay is algebraic (Haff's law, docs/physics.md sec. 7), the exponential is the thesis's fit model."
  - id: newtonian_mu05_a_rot
    quantity: energy_decay_rate_rotational
    value: 1.342
    uncertainty: 1.61e-2
    units: "1/time (thesis units, m = 1); a in <E_rot>(t) = 0.5 exp(-a t)"
    conditions: &newtonian_mu05 {packing_fraction: 0.494, mode: newtonian, rule: thesis-coulomb, friction: 0.5, thesis_cutoff_angle: 2.5132741228718345, kT: 0.3333333333333333}
    how_obtained: "quoted in the thesis sec. 4.3.1, as printed: fit of the rotational energy by 0.5 exp(-a t), sign given as a magnitude"
    note: "kT is the initial temperature 1/3; the thesis's velocity normalisation gave an initial <E> = 0.5."
  - id: newtonian_mu05_a_tr
    quantity: energy_decay_rate_translational
    value: 0.687
    uncertainty: 4.86e-3
    units: "1/time (thesis units, m = 1); a in <E_tr>(t) = 0.5 exp(-a t)"
    conditions: *newtonian_mu05
    how_obtained: "quoted in the thesis sec. 4.3.1, as printed: fit of the translational energy by 0.5 exp(-a t), sign given as a magnitude"
    note: "kT is the initial temperature 1/3; the decay is algebraic (Haff's law, docs/physics.md sec. 7), the exponential is the thesis's fit model."
  - id: newtonian_mu05_p2_rate
    quantity: p2_decay_rate
    value: 1.053
    uncertainty: 0.007
    units: "1/time (thesis units, m = 1); a in <P_2>(t) = b exp(-a t)"
    conditions: *newtonian_mu05
    how_obtained: "quoted in the thesis sec. 4.3.1, as printed: fit of <P_2>(t) by b exp(-a t)"
  - id: newtonian_mu0_p2_plateau
    quantity: p2_plateau
    value: 0.2
    uncertainty: null
    units: "dimensionless, long-time limit of <P_2(u(0).u(t))>"
    conditions: {packing_fraction: 0.494, mode: newtonian, rule: thesis-coulomb, friction: 0.0, thesis_cutoff_angle: 2.5132741228718345, kT: 0.3333333333333333}
    how_obtained: "quoted in the thesis sec. 4.3.1, as printed (free rotor, mu = 0)"
    note: "Agrees with the exact free Newtonian sphere plateau 1/5 (docs/physics.md sec. 7)."

notes:
  - id: brownian_rough_no_friction_effect
    kind: note
    text: >-
      Brownian rough spheres, mu = 0 ... 0.5: all MSD, <P_2> and energies are identical within noise
      (no effect of friction on the Brownian dynamics).
    conditions: *brownian_rough
    how_obtained: "stated in the thesis sec. 4.3.1"
  - id: newtonian_energy_fit_model
    kind: note
    text: >-
      Newtonian rough spheres with the thesis's rule (gamma_0 = 0.8 pi, initial kT = 1/3, initial
      <E> = 0.5 from its velocity normalisation): both energies were fitted by 0.5 exp(-a t); the
      rates are quoted as magnitudes.
    conditions: {packing_fraction: 0.494, mode: newtonian, rule: thesis-coulomb, thesis_cutoff_angle: 2.5132741228718345, kT: 0.3333333333333333}
    how_obtained: "stated in the thesis sec. 4.3.1"
  - id: D_t_vs_phi_trend
    kind: note
    quantity: D_t_long
    text: >-
      Smooth Brownian spheres at phi = 0.03, 0.1, 0.2, 0.29, 0.494: D_t decreases by about one decade
      from the free value to the freezing point.
    conditions: {packing_fraction: [0.03, 0.1, 0.2, 0.29, 0.494], mode: brownian, rule: smooth}
    how_obtained: "stated in the thesis sec. 4.4 (qualitative; no per-phi numbers are available here)"
  - id: D_r_vs_phi_trend
    kind: note
    quantity: D_r
    text: >-
      Smooth Brownian spheres: D_r is independent of phi (as it must be: nothing couples rotation to
      collisions of smooth spheres).
    conditions: {packing_fraction: [0.03, 0.1, 0.2, 0.29, 0.494], mode: brownian, rule: smooth}
    how_obtained: "stated in the thesis sec. 4.4"

# The thesis's figures are not available as data; only the quoted numbers above may be drawn.
curves: []
