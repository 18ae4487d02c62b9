"""Fig. 4.1: free-particle MSD against the exact EDBD law and 6 D_0 t, and <P_2> of the free rotor."""
import numpy as np

from edbd_figures import Figure, STANDARD_KEYS, common_parameters, errorband, grid

F = Figure(snakemake)  # noqa: F821
points = F.points_along("free_particle", "system.packing_fraction")[0]
fig, ax = grid(1, 3)
dilute = F.global_theory("diffusion")
for p in points:
    d = p.table("dynamics")
    s2 = p.sigma**2
    msd, msd_err = p.column(d, "msd")
    phi = p.param("system.packing_fraction")
    line = errorband(ax[0, 0], d["lag"], msd / s2, None if msd_err is None else msd_err / s2, marker=".", ls="none",
                     label=f"EDBD, {p.label()}")
    ratio = msd / (6.0 * p.D0 * d["lag"])
    ax[0, 1].plot(d["lag"], ratio, ".", color=line.get_color(), label=p.label())
    ax[0, 1].axhline(np.interp(phi, dilute["packing_fraction"], dilute["dilute_limit"]), color=line.get_color(),
                     ls=":", lw=1)
    p2, p2_err = p.column(d, "p2")
    errorband(ax[0, 2], d["lag"], p2, p2_err, marker=".", ls="none", color=line.get_color(), label=p.label())
if points:
    free = points[0]
    th = free.theory("free-particle")
    s2 = free.sigma**2
    ax[0, 0].plot(th["time"], th["msd_from_redraw"] / s2, "k-", lw=1, label="exact EDBD, origin at a redraw")
    ax[0, 0].plot(th["time"], th["msd_diffusive"] / s2, "k--", lw=1, label=r"$6 D_0 t$")
    ax[0, 1].plot(th["time"], th["msd_from_redraw"] / th["msd_diffusive"], "k-", lw=1, label="exact EDBD (cusps at redraws)")
    ax[0, 2].plot(th["time"], th["p2_brownian_rotor"], "k-", lw=1, label=r"exact rotor $f_2(\Delta t_r)^n f_2(s)$")
    ax[0, 2].plot(th["time"], th["p2_rotational_diffusion"], "k--", lw=1, label=r"$e^{-6 D_r t}$")
    F.cite("exact EDBD MSD 3 (kT/m)(n dt^2 + s^2), 6 D_0 t and the Brownian rotor f_l: docs/physics.md sec. 7 (edbd-theory --curve free-particle)")
    F.cite("dotted lines: dilute limit D/D_0 = 1 - 2 phi (docs/physics.md sec. 7, edbd-theory --curve diffusion)")
ax[0, 0].set(xscale="log", yscale="log", xlabel="t", ylabel=r"MSD / $\sigma^2$", title="mean-squared displacement")
ax[0, 1].set(xscale="log", xlabel="t", ylabel=r"MSD / $(6 D_0 t)$", title="the cusps are exact")
ax[0, 2].set(xscale="log", xlabel="t", ylabel=r"$\langle P_2 \rangle$", title="orientational correlation")
for a in ax[0]:
    a.legend(fontsize=7)
F.save(fig, "free Brownian particles",
       "EDBD mean-squared displacement of (nearly) free spheres against the exact law of the scheme (time origins at "
       "velocity redraws; cusps at every redraw) and 6 D_0 t; its ratio to 6 D_0 t, which tends to the dilute limit "
       "1 - 2 phi; and <P_2> against the exact Brownian rotor and ideal rotational diffusion.",
       common_parameters(points, STANDARD_KEYS))
