"""Fig. 4.20: MSD against t / tau_t for every packing fraction, smooth and rough, and <P_2> of
the rough spheres."""
from edbd_figures import Figure, grid, common_parameters

F = Figure(snakemake)  # noqa: F821
fig, ax = grid(1, 3)
everything = []
p2_series = "rough" if F.points("rough_phi_series") else "smooth"
for col, (study, name) in enumerate((("smooth_phi_series", "smooth"), ("rough_phi_series", "rough"))):
    points = F.points_along(study, "system.packing_fraction")[0]
    everything += points
    for p in points:
        d = p.table("dynamics")
        line = ax[0, col].loglog(d["lag"] / p.tau_t, d["msd"] / p.sigma**2, "-", lw=1, label=p.label())[0]
        if name == p2_series:
            ax[0, 2].semilogx(d["lag"], d["p2"], "-", color=line.get_color(), lw=1, label=f"{name}, {p.label()}")
    ax[0, col].set(xlabel=r"$t / \tau_t$", ylabel=r"MSD / $\sigma^2$", title=f"{name} spheres")
    ax[0, col].legend(fontsize=6)
ax[0, 2].set(xlabel="t", ylabel=r"$\langle P_2 \rangle$", title=f"rotation of the {p2_series} spheres")
ax[0, 2].legend(fontsize=6)
F.save(fig, "MSD against packing fraction",
       "Mean-squared displacement against t / tau_t (tau_t = a^2/D_0) for every packing fraction of the smooth and the "
       "rough (Coulomb) series, and <P_2> of the rough series: the plateau of caging grows towards freezing.",
       common_parameters(everything, ["system.n_particles", "system.radius", "dynamics.dt_t", "dynamics.dt_r"]))
