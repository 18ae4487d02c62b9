"""Figs. 4.16-4.20: D_t (long and short time) and D_r against phi, normalised by the free values,
with the low-density limit, van Blaaderen's formulas, the thesis's quoted numbers and any
reference curves in the reference folder (snakemake.params.kind: translational | rotational)."""
import numpy as np

from edbd_figures import Figure, STANDARD_KEYS, common_parameters, grid

F = Figure(snakemake)  # noqa: F821
kind = snakemake.params.kind  # noqa: F821
series = [("smooth_phi_series", "smooth", "o"), ("rough_phi_series", "rough", "s")]
fig, ax = grid(1, 1, width=5.5, height=4.2)
a = ax[0, 0]
everything = []
for study, name, marker in series:
    points = sorted(F.points(study), key=lambda p: float(p.param("system.packing_fraction")))
    if not points:
        continue
    everything += points
    phi = np.array([float(p.param("system.packing_fraction")) for p in points])
    rule = points[0].param("dynamics.rule")
    mu = points[0].param("dynamics.friction")
    label = f"{name} ({rule}" + (f", mu = {mu:g})" if name == "rough" else ")")
    if kind == "translational":
        for scalar, fill, what in (("D_t_long_over_D0", None, "long"), ("D_t_short_over_D0", "none", "short")):
            v = np.array([p.scalar(scalar) for p in points])
            a.errorbar(phi, v[:, 0], yerr=v[:, 1], fmt=marker + ("-" if what == "long" else ":"), mfc=fill,
                       label=f"EDBD {what}-time, {label}")
    else:
        v = np.array([p.scalar("D_r_over_Dr0") for p in points])
        a.errorbar(phi, v[:, 0], yerr=v[:, 1], fmt=marker + "-", label=f"EDBD, {label}")
theory = F.global_theory("diffusion")
if kind == "translational":
    a.plot(theory["packing_fraction"], theory["dilute_limit"], "k:", label=r"dilute limit $1 - 2\phi$")
    a.plot(theory["packing_fraction"], theory["van_blaaderen_short"], "c--", lw=1, label="van Blaaderen short (with HI)")
    a.plot(theory["packing_fraction"], theory["van_blaaderen_long"], "m--", lw=1, label="van Blaaderen long (with HI)")
    for s in F.reference.scalars("D_t_long_over_D0", mode="brownian"):
        phi0 = s.conditions.get("packing_fraction")
        a.plot([phi0], [s.value], "k*", ms=10, label=f"thesis, phi = {phi0:g} ({s.source.short})")
        F.cite(f"thesis D_t,long/D_0 = {s.value:g} at phi = {phi0:g}: {s.source.citation}; {s.how_obtained}")
    for q in ("D_t_long_over_D0", "D_t_short_over_D0"):
        F.reference_curves(a, q, x_quantity="packing_fraction")
    a.set(yscale="log", ylabel=r"$D_t / D_0$")
    F.cite("dilute limit 1 - 2 phi: docs/physics.md sec. 7; van Blaaderen, Peetermans, Maret, Dhont, J. Chem. Phys. 96, 4591 "
           "(1992), with hydrodynamic interactions (edbd-theory --curve diffusion)")
else:
    a.axhline(1.0, color="k", ls=":", label="free rotation (smooth spheres: exact)")
    for s in F.reference.scalars("D_r", mode="brownian"):
        free = F.reference.scalars("rotational_diffusion_free", mode="brownian", packing_fraction=s.conditions.get("packing_fraction"))
        if free:
            phi0 = s.conditions.get("packing_fraction")
            a.errorbar([phi0], [s.value / free[0].value], yerr=[s.uncertainty / free[0].value], fmt="k*", ms=10,
                       label=f"thesis rough, phi = {phi0:g} ({s.source.short})")
            F.cite(f"thesis D_r = {s.value:g} +- {s.uncertainty:g}, free {free[0].value:g}: {s.source.citation}; {s.how_obtained}")
    F.reference_curves(a, "D_r_over_Dr0", x_quantity="packing_fraction")
    a.set(ylabel=r"$D_r / D_{r,0}$")
a.set(xlabel=r"packing fraction $\phi$", xlim=(0, 0.52), title=f"{kind} diffusion against packing fraction")
a.legend(fontsize=6)
F.save(fig, f"{kind} diffusion against phi",
       ("Long-time (fit of the MSD's last decade) and short-time (first redraw intervals) translational diffusion "
        "coefficients, normalised by D_0 = kT dt_t/(2m)," if kind == "translational" else
        "Rotational diffusion coefficient from the decay of <P_2>, normalised by D_r,0 = kT dt_r/(2I),")
       + " for smooth and rough (Coulomb) Brownian hard spheres without hydrodynamic interactions.",
       common_parameters(everything, ["system.n_particles", "system.radius", "dynamics.dt_t", "dynamics.dt_r",
                                      "produce.duration"]), F.absent())
