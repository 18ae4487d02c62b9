# Key numbers against theory (free D_t and D_r, Z against Carnahan-Starling; the theory values from
# each point's state-point curve): the table results/checks/validation.csv; the job fails (and with
# it the workflow) when one is out of its tolerance, which is derived from the run's own standard errors.
CHECK_STUDIES = [s for s in ("free_particle", "smooth_phi_series") if s in STUDIES]


rule validation:
    input:
        code=SCRIPT_CODE,
        analyses=[f for s in CHECK_STUDIES for n in STUDIES[s]["points"] for f in analysis_files(s, n)],
        point_theory=[
            f for s in CHECK_STUDIES for n in STUDIES[s]["points"] for f in point_theory_files(s, n, ["state-point"])
        ],
    output:
        f"{RESULTS}/checks/validation.csv",
    params:
        studies={s: study_metadata(s) for s in CHECK_STUDIES},
    log:
        f"{RESULTS}/logs/checks/validation.log",
    shadow:
        "minimal"
    script:
        "../scripts/validate.py"
