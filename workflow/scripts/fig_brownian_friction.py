"""Fig. 4.11: Brownian rough spheres at phi = 0.494 for several friction coefficients: MSD,
<P_2>, energies and the fitted D_t, D_r against mu, with the thesis's quoted values."""
import numpy as np

from edbd_figures import Figure, STANDARD_KEYS, common_parameters, errorband, grid

F = Figure(snakemake)  # noqa: F821
points = F.points_along("brownian_friction", "dynamics.friction")[0]
fig, ax = grid(2, 2, width=5)
for p in points:
    mu = p.param("dynamics.friction")
    d, e = p.table("dynamics"), p.table("energies")
    msd, msd_err = p.column(d, "msd")
    line = errorband(ax[0, 0], d["lag"], msd / p.sigma**2, None if msd_err is None else msd_err / p.sigma**2,
                     marker=".", ms=3, ls="none", label=rf"$\mu$ = {mu:g}")
    p2, p2_err = p.column(d, "p2")
    errorband(ax[0, 1], d["lag"], p2, p2_err, marker=".", ms=3, ls="none", color=line.get_color(), label=rf"$\mu$ = {mu:g}")
    kT = float(p.param("system.kT"))
    ax[1, 0].plot(e["time"], e["translational"] / kT, "-", color=line.get_color(), lw=0.8, label=rf"$\mu$ = {mu:g}: $E_{{tr}}$")
    ax[1, 0].plot(e["time"], e["rotational"] / kT, "--", color=line.get_color(), lw=0.8, label=r"$E_{rot}$")
if points:
    th = points[0].theory("free-particle")
    ax[0, 0].plot(th["time"], th["msd_diffusive"] / points[0].sigma**2, "k:", lw=1, label=r"free, $6 D_0 t$")
    ax[0, 1].plot(th["time"], th["p2_brownian_rotor"], "k-", lw=0.8, label="free Brownian rotor (exact)")
    ax[0, 1].plot(th["time"], th["p2_rotational_diffusion"], "k:", lw=1, label=r"$e^{-6 D_r t}$")
    F.cite("free particle and free Brownian rotor: docs/physics.md sec. 7 (edbd-theory --curve free-particle)")
    equipartition = points[0].state_point("energy_equipartition") / float(points[0].param("system.kT"))
    ax[1, 0].axhline(equipartition, color="k", ls=":", lw=1, label="equipartition 3/2 kT")
    mus = np.array([float(p.param("dynamics.friction")) for p in points])
    for name, marker, label in (("D_t_long_over_D0", "o", r"$D_t^{long}/D_0$"), ("D_r_over_Dr0", "s", r"$D_r/D_{r,0}$")):
        v = np.array([p.scalar(name) for p in points])
        ax[1, 1].errorbar(mus, v[:, 0], yerr=v[:, 1], fmt=marker + "-", label=f"EDBD {label}")
    for s in F.reference.scalars("D_r", mode="brownian", packing_fraction=0.494):
        free = F.reference.scalars("rotational_diffusion_free", mode="brownian", packing_fraction=0.494)
        if free:
            ratio = s.value / free[0].value
            ax[1, 1].axhline(ratio, color="grey", ls="--", lw=1,
                             label=f"thesis D_r / D_r,0 = {s.value:g}/{free[0].value:g}")
            F.cite(f"thesis D_r = {s.value:g} +- {s.uncertainty:g} and its free value {free[0].value:g}: "
                   f"{s.source.citation}; {s.how_obtained}")
for s in F.reference.scalars("translational_energy", mode="brownian", packing_fraction=0.494):
    F.cite(f"thesis <E_tr> = <E_rot> = {s.value:g}: {s.source.citation}; {s.how_obtained}")
ax[0, 0].set(xscale="log", yscale="log", xlabel="t", ylabel=r"MSD / $\sigma^2$", title="translation")
ax[0, 1].set(xscale="log", xlabel="t", ylabel=r"$\langle P_2 \rangle$", title="rotation")
ax[1, 0].set(xlabel="t since start of production", ylabel="energy per particle / kT", title="energies")
ax[1, 1].set(xlabel=r"friction $\mu$", ylabel="normalised diffusion", title="fitted diffusion coefficients")
for a in ax.flat:
    a.legend(fontsize=6)
F.save(fig, "Brownian friction series",
       "Brownian rough spheres (correct Coulomb rule) near freezing: MSD, <P_2>, energies (equipartition) and the fitted "
       "long-time D_t/D_0 and D_r/D_r,0 against the friction coefficient. The bath redraws velocities and spins, so the "
       "energies stay at 3/2 kT for every mu; friction couples rotation to collisions and slows rotational diffusion.",
       common_parameters(points, STANDARD_KEYS))
