"""Beyond the thesis: the equation of state Z(phi) from the collision virial against
Carnahan-Starling and Percus-Yevick, with the relative deviation from CS."""
import numpy as np

from edbd_figures import Figure, grid, common_parameters

F = Figure(snakemake)  # noqa: F821
eos = F.global_theory("equation-of-state")
fig, ax = grid(1, 2, width=5)
everything = []
for study, name, marker in (("smooth_phi_series", "smooth", "o"), ("rough_phi_series", "rough", "s")):
    points, phi = F.points_along(study, "system.packing_fraction")
    if not points:
        continue
    everything += points
    z = np.array([p.scalar("compressibility_factor") for p in points])
    cs = np.array([p.state_point("Z_carnahan_starling") for p in points])
    rule = points[0].param("dynamics.rule")
    ax[0, 0].errorbar(phi, z[:, 0], yerr=z[:, 1], fmt=marker, mfc="none" if name == "rough" else None,
                      label=f"EDBD {name} ({rule})")
    ax[0, 1].errorbar(phi, z[:, 0] / cs - 1.0, yerr=z[:, 1] / cs, fmt=marker + "-", label=f"EDBD {name} ({rule})")
ax[0, 0].plot(eos["packing_fraction"], eos["Z_carnahan_starling"], "k-", lw=1, label="Carnahan-Starling")
ax[0, 0].plot(eos["packing_fraction"], eos["Z_percus_yevick_virial"], "b:", lw=1, label="Percus-Yevick (virial)")
ax[0, 0].plot(eos["packing_fraction"], eos["Z_percus_yevick_compressibility"], "r:", lw=1, label="Percus-Yevick (compr.)")
freezing = everything[0].state_point("freezing_packing_fraction")  # the same at every point
accuracy = everything[0].state_point("Z_carnahan_starling_relative_accuracy")
ax[0, 0].axvline(freezing, color="grey", lw=0.6, ls="--", label=f"freezing {freezing:g}")
ax[0, 1].axhline(0.0, color="k", lw=1)
ax[0, 1].axhspan(-accuracy, accuracy, color="grey", alpha=0.2, label=f"CS accuracy ~{100 * accuracy:g} %")
ax[0, 0].set(xlabel=r"$\phi$", ylabel=r"$Z = PV/(NkT)$", yscale="log", title="equation of state", xlim=(0, 0.52))
ax[0, 1].set(xlabel=r"$\phi$", ylabel=r"$Z / Z_{CS} - 1$", title="deviation from Carnahan-Starling", xlim=(0, 0.52))
for a in ax[0]:
    a.legend(fontsize=7)
F.cite("Carnahan & Starling, J. Chem. Phys. 51, 635 (1969); Percus-Yevick virial and compressibility routes "
       "(shared reference sec. 3; edbd-theory --curve equation-of-state, and state-point at each point)")
F.save(fig, "equation of state",
       "Compressibility factor from the collision virial (Brownian runs use the bath kT; rough spheres exchange "
       "tangential momentum too, so their Z is not the smooth-sphere EOS) against Carnahan-Starling, which is within "
       "0.1-0.3 % of precise simulations below freezing.",
       common_parameters(everything, ["system.n_particles", "system.radius", "dynamics.dt_t", "produce.duration"]))
