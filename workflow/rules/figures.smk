# The figure-level comparisons. Each figure names the studies it needs (it is made when they are
# all configured; optional studies are added when present), the theory curves it overlays per
# point (edbd-theory at the point's parameters) or globally, and its script. Every figure writes
# results/figures/<name>.png, .pdf and a caption file .txt (parameters, ensemble size, sources).
FIGURES = {
    "fig4_01_free_msd": dict(
        script="fig_free_particle.py",
        studies=["free_particle"],
        point_theory=["free-particle"],
        theory=["diffusion"],
    ),
    "fig4_02_lange_structure": dict(
        script="fig_structure.py", studies=["smooth_phi_series"], point_theory=["rdf", "structure-factor"]
    ),
    "fig4_03_lange_dynamics": dict(
        script="fig_lange_dynamics.py", studies=["smooth_phi_series"], point_theory=["free-particle"]
    ),
    "fig4_04_equilibration": dict(
        script="fig_equilibration.py", studies=["smooth_phi_series"], point_theory=["state-point"], states=True
    ),
    "fig4_07_newtonian_energies": dict(
        script="fig_newtonian.py",
        studies=["newtonian_thesis_rule", "newtonian_coulomb"],
        point_theory=["cooling", "state-point"],
        kind="energies",
    ),
    "fig4_08_newtonian_msd": dict(
        script="fig_newtonian.py",
        studies=["newtonian_thesis_rule", "newtonian_coulomb"],
        point_theory=["free-particle"],
        kind="msd",
    ),
    "fig4_09_newtonian_p2": dict(
        script="fig_newtonian.py",
        studies=["newtonian_thesis_rule", "newtonian_coulomb"],
        point_theory=["free-particle"],
        kind="p2",
    ),
    "fig4_10_newtonian_temperature_ratio": dict(
        script="fig_newtonian.py",
        studies=["newtonian_thesis_rule", "newtonian_coulomb"],
        point_theory=["cooling"],
        kind="ratio",
    ),
    "fig4_11_brownian_friction": dict(
        script="fig_brownian_friction.py", studies=["brownian_friction"], point_theory=["free-particle", "state-point"]
    ),
    "fig4_12_energy_conserving": dict(
        script="fig_energy_conserving.py",
        studies=["energy_conserving_newtonian", "energy_conserving_brownian"],
        point_theory=["free-particle"],
    ),
    "fig4_16_translational_diffusion": dict(
        script="fig_diffusion.py",
        studies=["smooth_phi_series"],
        optional=["rough_phi_series", "bd_pseudo_hard_sphere", "tomilov_soft_spheres"],
        theory=["diffusion"],
        kind="translational",
    ),
    "fig4_18_rotational_diffusion": dict(
        script="fig_diffusion.py",
        studies=["smooth_phi_series"],
        optional=["rough_phi_series"],
        theory=["diffusion"],
        kind="rotational",
    ),
    "fig4_20_msd_vs_phi": dict(
        script="fig_phi_series.py", studies=["smooth_phi_series"], optional=["rough_phi_series"]
    ),
    "fig4_21_independence": dict(
        script="fig_independence.py", studies=["radius_independence", "timestep_independence"]
    ),
    "eos_compressibility_factor": dict(
        script="fig_eos.py",
        studies=["smooth_phi_series"],
        optional=["rough_phi_series"],
        theory=["equation-of-state"],
        point_theory=["state-point"],
    ),
}

ACTIVE_FIGURES = {
    name: fig for name, fig in FIGURES.items() if all(s in STUDIES for s in fig["studies"])
}


FIGURE_INDEX = f"{RESULTS}/figures/index.csv"


# The manifest of the figure registry for this config: every figure, whether it is made (all its
# studies configured) or which studies it lacks, and its files.
rule figure_index:
    output:
        FIGURE_INDEX,
    params:
        rows=[
            [name, "yes" if name in ACTIVE_FIGURES else "no",
             " ".join(s for s in fig["studies"] if s not in STUDIES), " ".join(figure_outputs(name))]
            for name, fig in FIGURES.items()
        ],
    log:
        f"{RESULTS}/logs/figures/index.log",
    script:
        "../scripts/figure_index.py"


for _name, _fig in ACTIVE_FIGURES.items():

    rule:
        name:
            f"figure_{_name}"
        input:
            **figure_inputs(_fig),
        output:
            png=f"{RESULTS}/figures/{_name}.png",
            pdf=f"{RESULTS}/figures/{_name}.pdf",
            caption=f"{RESULTS}/figures/{_name}.txt",
        params:
            figure=_name,
            script=_fig["script"],
            kind=_fig.get("kind", ""),
            studies={s: study_metadata(s) for s in figure_studies(_fig)},
        log:
            f"{RESULTS}/logs/figures/{_name}.log",
        shadow:
            "minimal"
        resources:
            runtime=10,
        script:
            "../scripts/figure.py"
