"""Figs. 4.12-4.15: energy-conserving collision rules, smooth limit g' = 0 and genuinely rough
g' > 0, in Newtonian and Brownian dynamics: energies, MSD and <P_2>."""
from edbd_figures import Figure, STANDARD_KEYS, common_parameters, errorband, grid, missing

F = Figure(snakemake)  # noqa: F821
rows = [("energy_conserving_newtonian", "Newtonian"), ("energy_conserving_brownian", "Brownian")]
fig, ax = grid(2, 3)
everything = []
for r, (study, mode) in enumerate(rows):
    points = F.points_along(study, "dynamics.impulse_angle")[0]
    everything += points
    if not points:
        for a in ax[r]:
            missing(a, f"study {study} not configured")
        continue
    for p in points:
        g = p.param("dynamics.impulse_angle")
        e, d = p.table("energies"), p.table("dynamics")
        line = ax[r, 0].plot(e["time"], e["translational"], "-", lw=0.8, label=f"g' = {g:g}: $E_{{tr}}$")[0]
        ax[r, 0].plot(e["time"], e["rotational"], "--", color=line.get_color(), lw=0.8, label="$E_{rot}$")
        ax[r, 0].plot(e["time"], e["translational"] + e["rotational"], ":", color=line.get_color(), lw=1, label="total")
        msd, msd_err = p.column(d, "msd")
        errorband(ax[r, 1], d["lag"], msd / p.sigma**2, None if msd_err is None else msd_err / p.sigma**2,
                  marker=".", ms=3, ls="none", color=line.get_color(), label=f"g' = {g:g}")
        p2, p2_err = p.column(d, "p2")
        errorband(ax[r, 2], d["lag"], p2, p2_err, marker=".", ms=3, ls="none", color=line.get_color(), label=f"g' = {g:g}")
    th = points[0].theory("free-particle")
    column = "p2_newtonian_rotor" if mode == "Newtonian" else "p2_brownian_rotor"
    ax[r, 2].plot(th["time"], th[column], "k:", lw=1, label="free rotor")
    ax[r, 0].set(xlabel="t since start of production", ylabel="energy per particle", title=f"{mode}: energies")
    ax[r, 1].set(xscale="log", yscale="log", xlabel="t", ylabel=r"MSD / $\sigma^2$", title=f"{mode}: translation")
    ax[r, 2].set(xscale="log", xlabel="t", ylabel=r"$\langle P_2 \rangle$", title=f"{mode}: rotation")
    for a in ax[r]:
        a.legend(fontsize=6, ncol=2)
F.cite("free rotor (Newtonian f_2(t), Brownian f_2(dt_r)^n f_2(s)): docs/physics.md sec. 7 (edbd-theory --curve free-particle)")
F.save(fig, "energy-conserving rules",
       "Energy-conserving collisions (impulse at angle g' to the normal, physics.md sec. 3): g' = 0 is the smooth elastic "
       "limit (spins untouched, free-rotor <P_2>); g' > 0 exchanges translational and rotational energy at constant total "
       "energy (Newtonian: the total stays constant while T_tr and T_rot equilibrate).",
       common_parameters(everything, STANDARD_KEYS))
