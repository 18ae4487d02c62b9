# Lange, Caballero, Puertas, Fuchs 2009: Brownian hard spheres without hydrodynamic interactions.
# Parameters copied from docs/references.md section 1; schema: SCHEMA.md.
schema_version: 1
source:
  key: "Lange et al. 2009"
  citation: "E. Lange, J. B. Caballero, A. M. Puertas, M. Fuchs, J. Chem. Phys. 130, 174903 (2009)"
  doi: null
  arxiv: "0810.2510"
  url: "https://arxiv.org/abs/0810.2510"
system: >-
  Brownian hard spheres without hydrodynamic interactions (Lange's "standard system"): N = 1000,
  sigma = 1 (radius 0.5), Brownian time step dt_t = 0.01, packing fractions up to the freezing point.
  Reproducible by this project's own EDBD with these parameters (mode brownian, rule smooth).
units: "simulation units of the paper: sigma = 1"

scalars:
  - id: n_particles
    quantity: n_particles
    value: 1000
    uncertainty: null
    units: "count"
    conditions: {}
    how_obtained: "system parameter of the paper, as quoted in docs/references.md sec. 1"
  - id: radius
    quantity: radius
    value: 0.5
    uncertainty: null
    units: "length, sigma = 1"
    conditions: {}
    how_obtained: "system parameter of the paper (sigma = 1), as quoted in docs/references.md sec. 1"
  - id: sigma
    quantity: sigma
    value: 1.0
    uncertainty: null
    units: "length (the unit of length)"
    conditions: {}
    how_obtained: "system parameter of the paper, as quoted in docs/references.md sec. 1"
  - id: dt_t
    quantity: dt_t
    value: 0.01
    uncertainty: null
    units: "time (paper's simulation units)"
    conditions: {}
    how_obtained: "Brownian time step of the paper, as quoted in docs/references.md sec. 1"

notes:
  - id: phi_range
    kind: note
    quantity: packing_fraction
    text: "Packing fractions up to the freezing point (phi_f = 0.494 for monodisperse hard spheres)."
    how_obtained: "system description of the paper, as quoted in docs/references.md sec. 1"

# What the paper's figures show (no data here; see curves below).
figures:
  - {figure: "MSD", quantity: msd_over_sigma2, x_quantity: time, description: "mean squared displacement vs time, phi up to freezing"}
  - {figure: "g(r)", quantity: g_r, x_quantity: r_over_sigma, description: "radial distribution function"}
  - {figure: "S(k)", quantity: S_k, x_quantity: k_sigma, description: "static structure factor"}
  - {figure: "F_s(k = 7, t)", quantity: F_s, x_quantity: time, conditions: {k_sigma: 7.0}, description: "self-intermediate scattering function at k sigma = 7"}

# The paper's figure data are not available in this environment (only the abstract), so there are
# no curves. To overlay one, append an entry here with data obtained from the authors or digitised
# with a digitising tool (never by eye), either inline:
#   - quantity: msd_over_sigma2
#     x_quantity: time
#     label: "Lange et al. 2009, phi = 0.494"
#     units: {x: "time, paper units (sigma = 1)", y: "MSD / sigma^2"}
#     conditions: {packing_fraction: 0.494, n_particles: 1000, radius: 0.5, dt_t: 0.01, mode: brownian, rule: smooth}
#     origin: digitised
#     how_obtained: "digitised from Fig. N with <tool, version> by <who>, <date>"
#     x: [0.01, 0.1, 1.0]
#     y: [...]
# or as a CSV file next to this YAML (header line with column names, '#' comment lines allowed):
#     file: lange_2009_msd_phi0494.csv
#     x_column: t
#     y_column: msd
#     y_err_column: msd_err      # optional
# Run /usr/bin/python3 analysis/check_reference.py to validate. See analysis/README.md.
curves: []
