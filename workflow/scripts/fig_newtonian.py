"""Figs. 4.7-4.10: the Newtonian friction series at phi = 0.494 with the thesis-compatible and the
correct Coulomb rule: energies with the molecular-chaos cooling theory, MSD, <P_2> with the free
rotor, and the ratio T_rot/T_tr (snakemake.params.kind selects which)."""
import numpy as np

from edbd_figures import Figure, STANDARD_KEYS, common_parameters, errorband, grid, missing

F = Figure(snakemake)  # noqa: F821
kind = snakemake.params.kind  # noqa: F821
studies = [("newtonian_thesis_rule", "thesis-compatible rule (reproduction only)"),
           ("newtonian_coulomb", "correct Coulomb rule")]
fig, ax = grid(1, 2, width=5)
all_points = []
for col, (study, title) in enumerate(studies):
    a = ax[0, col]
    points = F.points_along(study, "dynamics.friction")[0]
    all_points += points
    if not points:
        missing(a, f"study {study} not configured")
        continue
    for p in points:
        mu = p.param("dynamics.friction")
        if kind in ("energies", "ratio"):
            e = p.table("energies")
            t = e["time"]
            keep = t > 0
            if kind == "energies":
                line = a.plot(t[keep], e["translational"][keep], "-", label=rf"$\mu$ = {mu:g}: $E_{{tr}}$")[0]
                a.plot(t[keep], e["rotational"][keep], "--", color=line.get_color(), label=r"$E_{rot}$")
            else:
                line = a.plot(t[keep], e["rotational"][keep] / e["translational"][keep], "-", label=rf"$\mu$ = {mu:g}")[0]
            th = p.theory("cooling")
            tk = th["time"] > 0
            if kind == "energies":
                a.plot(th["time"][tk], th["E_translational"][tk], ":", color=line.get_color(), lw=1)
                a.plot(th["time"][tk], th["E_rotational"][tk], "-.", color=line.get_color(), lw=0.8)
            else:
                a.plot(th["time"][tk], th["T_rotational"][tk] / th["T_translational"][tk], ":", color=line.get_color(), lw=1)
            if kind == "energies":
                for q, style in (("energy_decay_rate_translational", (0, (1, 3))), ("energy_decay_rate_rotational", (0, (3, 3)))):
                    for s in F.reference.scalars(q, mode="newtonian", rule=p.param("dynamics.rule"), friction=mu):
                        e0 = p.state_point("energy_equipartition")  # 3 kT/2 at the start
                        a.plot(t[keep], e0 * np.exp(-s.value * t[keep]), color="grey", ls=style, lw=1)
                        F.cite(f"grey: the thesis's exponential fit {e0:g} exp(-a t), a = {s.value:g} ({q}, mu = {mu:g}): "
                               f"{s.source.citation}; {s.how_obtained}")
        else:
            d = p.table("dynamics")
            y, err = p.column(d, kind)
            if kind == "msd":
                y, err = y / p.sigma**2, None if err is None else err / p.sigma**2
            errorband(a, d["lag"], y, err, marker=".", ms=3, ls="-", lw=0.6, label=rf"$\mu$ = {mu:g}")
    if kind in ("msd", "p2"):
        th = points[0].theory("free-particle")
    if kind == "msd":
        a.plot(th["time"], th["msd_diffusive"] / points[0].sigma**2, "k:", lw=1, label="ballistic, initial kT")
        a.set(xscale="log", yscale="log", ylabel=r"MSD / $\sigma^2$")
    elif kind == "p2":
        a.plot(th["time"], th["p2_newtonian_rotor"], "k:", lw=1, label=r"free rotor $f_2(t)$, initial kT")
        for s in F.reference.scalars("p2_plateau", mode="newtonian"):
            a.axhline(s.value, color="grey", ls="--", lw=0.8, label=f"thesis plateau {s.value:g}")
            F.cite(f"free-rotor plateau: {s.source.citation}; {s.how_obtained}")
        a.set(xscale="log", ylabel=r"$\langle P_2 \rangle$")
    elif kind == "energies":
        # The y range of the simulated energies (the thesis's exponentials fall far below them).
        lows = [min(p.table("energies")["translational"].min(), p.table("energies")["rotational"].min()) for p in points]
        a.set(xscale="log", yscale="log", ylabel="energy per particle", ylim=(0.3 * max(min(lows), 1e-300), 2.0))
    else:
        a.axhline(1.0, color="grey", lw=0.5)
        a.set(xscale="log", ylabel=r"$T_{rot} / T_{tr}$")
    a.set(xlabel="t", title=title)
    a.legend(fontsize=6, ncol=2)
if kind in ("energies", "ratio"):
    F.cite("dotted/dash-dotted: homogeneous cooling of the configured rule in the molecular-chaos approximation "
           "(Enskog rate with the Carnahan-Starling contact value, Maxwellian velocities and spins, from the mean T_tr and T_rot "
           "of the start states; docs/physics.md sec. 7; "
           "edbd-theory --curve cooling)")
else:
    F.cite("dotted: free Newtonian sphere at the initial temperature, ballistic 3 (kT/m) t^2 and f_2(t) (docs/physics.md sec. 7)")
descriptions = {
    "energies": "Translational (solid) and rotational (dashed) kinetic energy per particle of Newtonian rough spheres "
                "started at kT = 1/3 (E = 0.5 as in the thesis), for each friction coefficient, against homogeneous "
                "cooling theory and the thesis's exponential fits. The thesis's rule uses 7/5 instead of 7/2 (an "
                "effective friction 0.4 mu) and a contact-angle cut-off; the cooling is algebraic (Haff), not exponential.",
    "msd": "Mean-squared displacement of the cooling Newtonian rough spheres (ballistic, then caged, slowing down as the "
           "gas cools).",
    "p2": "<P_2> of the body axis: the free rotor f_2(t) (plateau 1/5) for mu = 0; friction couples spin to collisions.",
    "ratio": "Ratio of rotational to translational temperature: the cooling theory predicts a constant long-time "
             "ratio; the thesis's rule with its cut-off can feed rotational energy.",
}
F.save(fig, f"Newtonian friction series: {kind}", descriptions[kind], common_parameters(all_points, STANDARD_KEYS))
