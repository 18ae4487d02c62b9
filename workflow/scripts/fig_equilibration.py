"""Fig. 4.4: equilibration monitors (MSD, F_s, Q6, solid fraction) with the crystallinity check."""
import h5py
import yaml

from edbd_figures import Figure, grid

F = Figure(snakemake)  # noqa: F821
points = F.lange_points()
q6_fcc = points[0].state_point("q6_perfect_fcc")
fig, ax = grid(1, 4, width=3.6)
criteria = {}
for p in points:
    color = None
    for k, path in enumerate(p.equilibrated_states()):
        with h5py.File(path, "r") as f:
            o = f["observables"]
            t = o["monitor_time"][()]
            text = f["provenance/config_yaml"][()]
            eq = yaml.safe_load(text.decode() if isinstance(text, bytes) else text)["equilibrate"]
            criteria = eq
            label = f"{p.label()}" if k == 0 else None
            line = ax[0, 0].plot(t, o["monitor_msd_sigma2"][()], ".-", color=color, label=label)[0]
            color = line.get_color()
            ax[0, 1].plot(t, o["monitor_fs"][()], ".-", color=color, label=label)
            ax[0, 2].plot(t, o["monitor_q6"][()], ".-", color=color, label=label)
            ax[0, 3].plot(t, o["monitor_solid_fraction"][()], ".-", color=color, label=label)
if criteria:
    ax[0, 0].axhline(criteria["min_msd_sigma2"], color="k", ls=":", label="criterion")
    ax[0, 1].axhline(criteria["fs_threshold"], color="k", ls=":", label="criterion")
    ax[0, 2].axhline(criteria["q6_max"], color="k", ls=":", label="q6_max (+ 3 x random-bond Q6)")
    ax[0, 2].axhline(q6_fcc, color="grey", ls="--", lw=0.8, label="perfect fcc")
ax[0, 0].set(xlabel="equilibration time", ylabel=r"MSD / $\sigma^2$", title="displacement since the start")
ax[0, 1].set(xlabel="equilibration time", ylabel=r"$F_s(k\sigma = 7)$", title="memory of the start")
ax[0, 2].set(xlabel="equilibration time", ylabel=r"global $Q_6$", yscale="log", title="crystallinity")
ax[0, 3].set(xlabel="equilibration time", ylabel="solid-like fraction", title="ten Wolde solid bonds")
for a in ax[0]:
    a.legend(fontsize=7)
F.cite(f"perfect fcc Q6 = {q6_fcc:.6f}: Steinhardt, Nelson, Ronchetti, Phys. Rev. B 28, 784 (1983) "
       "(edbd-theory --curve state-point)")
F.save(fig, "equilibration monitors",
       "edbd-equilibrate's criteria at every check, one line per system: MSD since the start, F_s(k sigma = 7) relative to "
       "the start (memory of the compressed start), global bond order Q6 (crystal remnants; perfect fcc "
       f"{q6_fcc:.3f}) and the solid-like fraction. A system is equilibrated when all criteria hold at once; otherwise the stage fails.",
       "equilibration dynamics and criteria: " + ", ".join(f"{k} = {v}" for k, v in criteria.items()))
