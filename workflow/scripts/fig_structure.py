"""Figs. 4.2: g(r) and S(k) of Lange's standard system at phi = 0.45 and 0.494 with PY and VW."""
from edbd_figures import Figure, STANDARD_KEYS, common_parameters, errorband, grid, missing

F = Figure(snakemake)  # noqa: F821
points = F.lange_points()
fig, ax = grid(1, 2, width=5)
for shift, p in enumerate(points):
    phi = p.param("system.packing_fraction")
    g, gt = p.table("rdf"), p.theory("rdf")
    gv, ge = p.column(g, "g")
    line = errorband(ax[0, 0], g["r"] / p.sigma, gv + shift, ge, marker=".", ms=3, ls="none", label=f"EDBD, {p.label()}")
    ax[0, 0].plot(gt["r_over_sigma"], gt["g_verlet_weis"] + shift, "-", color="k", lw=0.8)
    ax[0, 0].plot(gt["r_over_sigma"], gt["g_percus_yevick"] + shift, "--", color="k", lw=0.8)
    s, st = p.table("structure_factor"), p.theory("structure-factor")
    sv, se = p.column(s, "S")
    errorband(ax[0, 1], s["k"] * p.sigma, sv + shift, se, marker="o", ms=3, ls="none", color=line.get_color(),
              label=f"EDBD, {p.label()}")
    ax[0, 1].plot(st["k_sigma"], st["S_verlet_weis"] + shift, "-", color="k", lw=0.8)
    ax[0, 1].plot(st["k_sigma"], st["S_percus_yevick"] + shift, "--", color="k", lw=0.8)
    F.reference_curves(ax[0, 0], "g_r", x_quantity="r_over_sigma", packing_fraction=phi)
    F.reference_curves(ax[0, 1], "S_k", x_quantity="k_sigma", packing_fraction=phi)
    for peak in F.reference.scalars("S_k_peak_k_sigma", packing_fraction=phi):
        ax[0, 1].axvline(peak.value, color="grey", ls=":", lw=1, label=f"peak k sigma ~ {peak.value:g} ({peak.source.short})")
        F.cite(f"S(k) peak position: {peak.source.citation}; {peak.how_obtained}")
if not points:
    missing(ax[0, 0], "no smooth_phi_series points configured")
ax[0, 0].plot([], [], "k-", lw=0.8, label="Verlet-Weis")
ax[0, 0].plot([], [], "k--", lw=0.8, label="Percus-Yevick")
ax[0, 0].set(xlim=(0.8, 3.5), xlabel=r"$r/\sigma$", ylabel="g(r) (shifted by 1 per phi)", title="pair distribution")
ax[0, 1].set(xlim=(0, 25), xlabel=r"$k\sigma$", ylabel="S(k) (shifted by 1 per phi)", title="static structure factor")
for a in ax[0]:
    a.legend(fontsize=7)
F.cite("Percus-Yevick (Wertheim's c(r)) and Verlet-Weis corrected g(r), S(k): docs/references.md sec. 3 (edbd-theory --curve rdf, structure-factor)")
F.save(fig, "structure of Lange's standard system",
       "Radial distribution function g(r) and structure factor S(k) (FFT on the grid, shell averages) of smooth Brownian "
       "hard spheres against Percus-Yevick and Verlet-Weis; Lange et al. 2009 curves are overlaid when present in the "
       "reference folder.",
       common_parameters(points, STANDARD_KEYS), F.absent(("Lange et al. 2009",)))
