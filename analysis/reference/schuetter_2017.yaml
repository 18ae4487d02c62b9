# Schuetter, Roller, Kick, Meijer, Zumbusch 2017: confocal tracking of PMMA hard-sphere colloids.
# Parameters copied from docs/references.md section 1 (as quoted in the thesis);
# schema: SCHEMA.md. The condition key "particle" distinguishes tracer and host spheres.
schema_version: 1
source:
  key: "Schuetter et al. 2017"
  citation: "S. Schuetter, J. Roller, A. Kick, J.-M. Meijer, A. Zumbusch, Soft Matter 13 (2017)"
  doi: "10.1039/c7sm01400g"
  arxiv: null
  url: "https://doi.org/10.1039/c7sm01400g"
system: >-
  Experiment: confocal-microscopy tracking of PMMA hard-sphere colloids (tracer and host particles),
  translational and rotational diffusion vs phi (their Figs. 6 and 7A). Hydrodynamic interactions are
  present in the experiment (compare with van Blaaderen et al. 1992, not with the EDBD directly).
units: "SI; temperature in degrees Celsius as quoted"

scalars:
  - id: tracer_radius
    quantity: radius
    value: 2.75e-6
    uncertainty: null
    units: "m"
    conditions: {particle: tracer}
    how_obtained: "as quoted in the thesis (docs/references.md sec. 1): tracer radius 2.75 um"
  - id: host_radius
    quantity: radius
    value: 2.50e-6
    uncertainty: null
    units: "m"
    conditions: {particle: host}
    how_obtained: "as quoted in the thesis (docs/references.md sec. 1): host radius 2.50 um"
  - id: temperature
    quantity: temperature
    value: 23.0
    uncertainty: null
    units: "degC"
    conditions: {}
    how_obtained: "as quoted in the thesis (docs/references.md sec. 1): T = 23 C"
  - id: viscosity
    quantity: viscosity
    value: 2.17945e-3
    uncertainty: null
    units: "Pa s"
    conditions: {}
    how_obtained: "solvent viscosity as quoted in the thesis (docs/references.md sec. 1)"
  - id: host_D_t_free
    quantity: translational_diffusion_free
    value: 3.982e-14
    uncertainty: null
    units: "m^2/s"
    conditions: {particle: host}
    how_obtained: "free value D_t,host as quoted in the thesis (docs/references.md sec. 1)"
  - id: tracer_D_t_free
    quantity: translational_diffusion_free
    value: 3.620e-14
    uncertainty: null
    units: "m^2/s"
    conditions: {particle: tracer}
    how_obtained: "free value D_t,tracer as quoted in the thesis (docs/references.md sec. 1)"
  - id: host_tau_t
    quantity: translational_relaxation_time
    value: 156.96
    uncertainty: null
    units: "s, tau_t = a^2/D_t"
    conditions: {particle: host}
    how_obtained: "tau_t,host as quoted in the thesis (docs/references.md sec. 1)"
    note: "Equals radius^2 / D_t,host of this file (checked arithmetic), the definition of docs/physics.md sec. 4."
  - id: tracer_tau_t
    quantity: translational_relaxation_time
    value: 208.91
    uncertainty: null
    units: "s, tau_t = a^2/D_t"
    conditions: {particle: tracer}
    how_obtained: "tau_t,tracer as quoted in the thesis (docs/references.md sec. 1)"
    note: "Equals radius^2 / D_t,tracer of this file (checked arithmetic)."
  - id: tracer_D_r_free
    quantity: rotational_diffusion_free
    value: 3.59e-3
    uncertainty: null
    units: "1/s"
    conditions: {particle: tracer}
    how_obtained: "free value D_r,tracer as quoted in the thesis (docs/references.md sec. 1)"
  - id: tracer_tau_r
    quantity: rotational_relaxation_time
    value: 278.55
    uncertainty: null
    units: "s, tau_r = 1/D_r"
    conditions: {particle: tracer}
    how_obtained: "tau_r,tracer as quoted in the thesis (docs/references.md sec. 1)"
    note: "Equals 1 / D_r,tracer of this file (checked arithmetic)."

notes:
  - id: hydrodynamics
    kind: note
    text: >-
      Hydrodynamic interactions are present in the experiment; the EDBD has none, so the experimental
      trend to compare with is van Blaaderen et al. 1992 (van_blaaderen_1992.yaml).
    how_obtained: "docs/references.md sec. 1 and 2"

figures:
  - {figure: "Fig. 6", quantity: D_t_long_over_D0, x_quantity: packing_fraction, description: "translational diffusion vs phi (normalisation as in the paper)"}
  - {figure: "Fig. 7A", quantity: D_r_over_Dr0, x_quantity: packing_fraction, description: "rotational diffusion vs phi (normalisation as in the paper)"}

# The paper's figure data are not available in this environment (only the abstract), so there are
# no curves. Drop in author-provided or tool-digitised (never eyeballed) curves as entries here,
# with inline arrays (x:, y:, optional y_err:) or a CSV file next to this YAML (file:, x_column:,
# y_column:, optional y_err_column:); use conditions {particle: tracer} or {particle: host}.
# Schema and a worked example: SCHEMA.md and analysis/README.md.
curves: []
