"""Fig. 4.3: F_s(k sigma = 7, t) and MSD of Lange's standard system at phi = 0.45 and 0.494."""
from edbd_figures import Figure, STANDARD_KEYS, common_parameters, errorband, grid

F = Figure(snakemake)  # noqa: F821
points = F.lange_points()
fig, ax = grid(1, 2, width=5)
for p in points:
    phi = p.param("system.packing_fraction")
    d = p.table("dynamics")
    fs, fs_err = p.column(d, "fs")
    line = errorband(ax[0, 0], d["lag"], fs, fs_err, marker=".", ls="none", label=f"EDBD, {p.label()}")
    msd, msd_err = p.column(d, "msd")
    s2 = p.sigma**2
    errorband(ax[0, 1], d["lag"], msd / s2, None if msd_err is None else msd_err / s2, marker=".", ls="none",
              color=line.get_color(), label=f"EDBD, {p.label()}")
    F.reference_curves(ax[0, 0], "F_s", x_quantity="time", packing_fraction=phi)
    F.reference_curves(ax[0, 1], "msd_over_sigma2", x_quantity="time", packing_fraction=phi)
if points:
    th = points[0].theory("free-particle")
    s2 = points[0].sigma**2
    ax[0, 0].plot(th["time"], th["fs_from_redraw"], "k--", lw=1, label="free particle")
    ax[0, 1].plot(th["time"], th["msd_diffusive"] / s2, "k--", lw=1, label=r"free, $6 D_0 t$")
    ax[0, 1].plot(th["time"], th["msd_from_redraw"] / s2, "k-", lw=0.8, label="free, exact EDBD")
    F.cite("free-particle MSD and F_s = exp(-k^2 MSD/6): docs/physics.md sec. 7 (edbd-theory --curve free-particle)")
    k = points[0].param("analyse.fs_k_sigma")
ax[0, 0].set(xscale="log", xlabel="t", ylabel=r"$F_s(k, t)$", title=r"self-intermediate scattering, $k\sigma$ = "
             + (f"{k:g}" if points else "?"))
ax[0, 1].set(xscale="log", yscale="log", xlabel="t", ylabel=r"MSD / $\sigma^2$", title="mean-squared displacement")
for a in ax[0]:
    a.legend(fontsize=7)
F.save(fig, "dynamics of Lange's standard system",
       "Self-intermediate scattering function at k sigma = 7 (the S(k) peak) and MSD of smooth Brownian hard spheres "
       "near freezing, against the free particle; the slowing down is the cage effect. Lange et al. 2009 curves are "
       "overlaid when present in the reference folder.",
       common_parameters(points, STANDARD_KEYS), F.absent(("Lange et al. 2009",)))
