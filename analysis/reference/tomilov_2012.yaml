# Tomilov, Videcoq, Chartier, Ala-Nissila, Vattulainen 2012: Brownian dynamics of soft spheres.
# Parameters copied from docs/references.md section 1 (as quoted in the thesis);
# schema: SCHEMA.md.
schema_version: 1
source:
  key: "Tomilov et al. 2012"
  citation: "A. Tomilov, A. Videcoq, T. Chartier, T. Ala-Nissila, I. Vattulainen, J. Chem. Phys. 137, 014503 (2012)"
  doi: null
  arxiv: null
  url: null
system: >-
  Time-stepped Brownian dynamics of soft spheres, V ~ r^-12, without (and with) hydrodynamic
  interactions; MSD at phi = 0.001, 0.2, 0.5 (their Fig. 7) and D vs phi (their Fig. 8). The method can
  be re-run independently as a cross-check of the hard-sphere results.
units: "SI"

scalars:
  - id: r_c
    quantity: radius
    value: 3.0e-7
    uncertainty: null
    units: "m"
    conditions: {}
    how_obtained: "particle radius r_c as quoted in the thesis (docs/references.md sec. 1)"
  - id: D_free
    quantity: translational_diffusion_free
    value: 7.17e-13
    uncertainty: null
    units: "m^2/s"
    conditions: {}
    how_obtained: "free diffusion coefficient D_free as quoted in the thesis (docs/references.md sec. 1)"

figures:
  - {figure: "Fig. 7", quantity: msd, x_quantity: time, conditions: {packing_fraction: [0.001, 0.2, 0.5]}, description: "mean squared displacement at phi = 0.001, 0.2, 0.5"}
  - {figure: "Fig. 8", quantity: D_t_long_over_D0, x_quantity: packing_fraction, description: "diffusion coefficient vs phi (normalisation as in the paper)"}

# The paper's figure data are not available in this environment (only the abstract), so there are
# no curves. Drop in author-provided or tool-digitised (never eyeballed) curves as entries here,
# with inline arrays (x:, y:, optional y_err:) or a CSV file next to this YAML (file:, x_column:,
# y_column:, optional y_err_column:); state hydrodynamics: false/true in the conditions.
# Schema and a worked example: SCHEMA.md and analysis/README.md.
curves: []
