# van Blaaderen, Peetermans, Maret, Dhont 1992: experimental self-diffusion of hard-sphere colloids
# with hydrodynamic interactions, as the two formulas of docs/references.md section 2.
# The curves are computed from these formulas by the project's C++ theory library
# (src/theory/hard_sphere_theory.hpp), so no data are stored; this file exists so that figures can
# cite the source from the reference folder. Schema: SCHEMA.md.
schema_version: 1
source:
  key: "van Blaaderen et al. 1992"
  citation: "A. van Blaaderen, J. Peetermans, G. Maret, J. K. G. Dhont, J. Chem. Phys. 96, 4591 (1992)"
  doi: null
  arxiv: null
  url: null
system: >-
  Hard-sphere colloids with hydrodynamic interactions: short- and long-time self-diffusion
  coefficients vs packing fraction (an experimental trend; compare with Schuetter et al. 2017).
units: "dimensionless (D / D_0 vs phi)"

scalars: []

notes:
  - id: D_short
    kind: formula
    quantity: D_t_short_over_D0
    text: "Short-time self-diffusion coefficient relative to free diffusion, with hydrodynamics."
    expression: "D_s^short/D_0 = (1 - phi)/(1 + 1.5 phi)"
    how_obtained: "formula as given in docs/references.md sec. 2; computed by hard_sphere_theory.hpp"
  - id: D_long
    kind: formula
    quantity: D_t_long_over_D0
    text: "Long-time self-diffusion coefficient relative to free diffusion, with hydrodynamics."
    expression: "D_s^long/D_0 = (1 - phi)^3/(1 + 1.5 phi + 2 phi^2 + 3 phi^3)"
    how_obtained: "formula as given in docs/references.md sec. 2; computed by hard_sphere_theory.hpp"

curves: []
