"""Figs. 4.16-4.20: D_t (long and short time) and D_r against phi, normalised by the free values,
with the low-density limit, van Blaaderen's formulas, the thesis's quoted numbers and any
reference curves in the reference folder (snakemake.params.kind: translational | rotational).
The translational figure also draws the time-stepping Brownian dynamics (docs/physics.md sec. 8)
of pseudo hard spheres along the smooth series' packing fractions (study bd_pseudo_hard_sphere)
and of Tomilov et al.'s soft-sphere model (study tomilov_soft_spheres), and its caption closes
with the two methods' D_t,long/D_0 side by side at every phi."""
import math

import numpy as np

from edbd_figures import Figure, STANDARD_KEYS, common_parameters, grid

F = Figure(snakemake)  # noqa: F821
kind = snakemake.params.kind  # noqa: F821
series = [("smooth_phi_series", "smooth", "o"), ("rough_phi_series", "rough", "s")]
fig, ax = grid(1, 1, width=10, height=4.2)
a = ax[0, 0]
everything = []
for study, name, marker in series:
    points, phi = F.points_along(study, "system.packing_fraction")
    if not points:
        continue
    everything += points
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
# Time-stepping Brownian dynamics (src/bd): the pseudo hard spheres along the smooth series and
# Tomilov et al.'s soft spheres, simulated here (never their data).
bd_series = [
    ("bd_pseudo_hard_sphere", "D", "BD, pseudo hard spheres (Mie 50/49, phi_eff from B_2)"),
    ("tomilov_soft_spheres", "^", "Tomilov et al.'s model (inverse power law n = 12), simulated here"),
]
notes = []
if kind == "translational":
    for study, marker, name in bd_series:
        points, phi = F.points_along(study, "system.packing_fraction")
        if not points:
            continue
        everything += points
        v = np.array([p.scalar("D_t_long_over_D0") for p in points])
        dt = {f"{float(p.param('dynamics.bd_time_step')) * p.D0 / p.sigma ** 2:.2g}" for p in points}
        a.errorbar(phi, v[:, 0], yerr=v[:, 1], fmt=marker + "--", mfc="none",
                   label=f"{name}, long-time, " + r"$\Delta t$ = " + "/".join(sorted(dt)) + r" $\sigma^2/D_0$")
    smooth = {round(float(p.param("system.packing_fraction")), 9): p for p in F.points("smooth_phi_series")}
    bd = {round(float(p.param("system.packing_fraction")), 9): p for p in F.points("bd_pseudo_hard_sphere")}
    common = sorted(set(smooth) & set(bd))
    if common:
        notes.append("D_t,long/D_0 of the two methods side by side (error: the jackknife standard error over the "
                     "independent systems; z = difference / combined standard error):")
        notes.append("  phi    event-driven (hard spheres)   Brownian dynamics (pseudo hard spheres)   dt D_0/sigma^2   z")
        for phi0 in common:
            (e, se), (b, sb) = smooth[phi0].scalar("D_t_long_over_D0"), bd[phi0].scalar("D_t_long_over_D0")
            z = (b - e) / math.hypot(se, sb) if math.hypot(se, sb) > 0 else math.nan
            step = float(bd[phi0].param("dynamics.bd_time_step")) * bd[phi0].D0 / bd[phi0].sigma ** 2
            notes.append(f"  {phi0:<6g} {e:.4f} +- {se:.4f}               {b:.4f} +- {sb:.4f}"
                         f"                        {step:.3g}          {z:+.1f}")
    tomilov = F.points_along("tomilov_soft_spheres", "system.packing_fraction")[0]
    if tomilov:
        p0 = tomilov[0]
        notes.append(
            "Tomilov et al.'s model as simulated here: inverse power law epsilon (sigma/r)^n, n = "
            f"{p0.param('dynamics.bd_exponent')}, epsilon = {p0.param('dynamics.bd_epsilon_over_kT')} kT, "
            f"sigma = 2 a, cut and shifted at {p0.param('dynamics.bd_cutoff')} sigma (sigma, epsilon and the cutoff "
            "are ASSUMPTIONS: Tomilov et al.'s values are not known here), in their units: a = "
            f"{p0.param('system.radius')} m, D_0 = {p0.D0:.4g} m^2/s (kT dt_t/(2m)), packing fractions from a: "
            + ", ".join(f"phi = {float(p.param('system.packing_fraction')):g}: "
                        f"{p.scalar('D_t_long_over_D0')[0]:.4f} +- {p.scalar('D_t_long_over_D0')[1]:.4f}"
                        for p in tomilov) + ".")
        F.cite("Tomilov et al.'s model: A. Tomilov et al., J. Chem. Phys. 137, 014503 (2012), as described in "
               "docs/references.md sec. 1 (radius 3e-7 m, D_free 7.17e-13 m^2/s, phi = 0.001, 0.2, 0.5), re-simulated "
               "by src/bd (docs/physics.md sec. 8); not their data")
    if bd:
        F.cite("pseudo hard sphere: Jover et al., J. Chem. Phys. 137, 144505 (2012), effective diameter from B_2 "
               "(Baez et al. 2018), docs/references.md sec. 5")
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
a.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.02, 1.0))
F.save(fig, f"{kind} diffusion against phi",
       ("Long-time (fit of the MSD's last decade) and short-time (first redraw intervals) translational diffusion "
        "coefficients, normalised by D_0 = kT dt_t/(2m)," if kind == "translational" else
        "Rotational diffusion coefficient from the decay of <P_2>, normalised by D_r,0 = kT dt_r/(2I),")
       + " for smooth and rough (Coulomb) Brownian hard spheres without hydrodynamic interactions"
       + (" (event-driven), and from time-stepping Brownian dynamics (Leimkuhler-Matthews) of pseudo hard spheres "
          "and of Tomilov et al.'s soft-sphere model (their units; D_0 = kT dt_t/(2m) is the same free diffusion "
          "coefficient in both methods)." if kind == "translational" else "."),
       common_parameters(everything, ["system.n_particles", "system.radius", "dynamics.dt_t", "dynamics.dt_r",
                                      "produce.duration"]), [*F.absent(), *notes])
