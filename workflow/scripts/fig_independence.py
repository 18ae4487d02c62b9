"""Fig. 4.21: radius and time-step independence: MSD / sigma^2 against t / tau_t collapses, and
D_t / D_0, D_r / D_r,0 do not depend on the radius or on dt_t at fixed dt_t / dt_r."""
import numpy as np

from edbd_figures import Figure, grid, common_parameters, missing

F = Figure(snakemake)  # noqa: F821
studies = [("radius_independence", "system.radius", "a"), ("timestep_independence", "dynamics.dt_t", r"\Delta t_t")]
fig, ax = grid(1, 3)
everything = []
for col, (study, key, symbol) in enumerate(studies):
    points = F.points_along(study, key)[0]
    everything += points
    if not points:
        missing(ax[0, col], f"study {study} not configured")
        continue
    x = []
    for p in points:
        d = p.table("dynamics")
        value = float(p.param(key))
        x.append(value)
        ax[0, col].loglog(d["lag"] / p.tau_t, d["msd"] / p.sigma**2, "-", lw=1, label=rf"${symbol}$ = {value:g}")
    ax[0, col].set(xlabel=r"$t / \tau_t$", ylabel=r"MSD / $\sigma^2$", title=f"varying ${symbol}$")
    ax[0, col].legend(fontsize=7)
    x = np.array(x) / x[0]
    for name, marker in (("D_t_long_over_D0", "o"), ("D_r_over_Dr0", "s")):
        v = np.array([p.scalar(name) for p in points])
        ax[0, 2].errorbar(x, v[:, 0], yerr=v[:, 1], fmt=marker + "-", label=f"{name}, varying ${symbol}$")
ax[0, 2].set(xscale="log", xlabel="parameter / its first value", ylabel="normalised diffusion coefficient",
             title="independence")
ax[0, 2].legend(fontsize=6)
F.save(fig, "radius and time-step independence",
       "In reduced units (lengths in sigma, times in tau_t = a^2/D_0) the EDBD results must not depend on the radius; "
       "at fixed dt_t/dt_r and small dt_t compared with the collision time they must not depend on dt_t either. Runs "
       "cover the same number of tau_t.",
       common_parameters(everything, ["system.n_particles", "system.packing_fraction", "dynamics.rule"]))
