"""Key numbers against theory: free D_t against the dilute limit 1 - 2 phi, free D_r against the
free value (exact for smooth spheres), and Z against Carnahan-Starling (phi <= 0.45). Tolerances
come from each run's own standard error: k SE with k the two-sided 99.73 % Student-t quantile for
the ensemble's degrees of freedom for the fitted D (3 for one system), k = 3 for Z (block
averages of ~40 blocks per system), plus the documented accuracy of Carnahan-Starling (0.3 %,
docs/physics.md sec. 7) for Z. The expected values and that accuracy are the theory library's, from
each point's edbd-theory --curve state-point. Writes results/checks/validation.csv; exits non-zero
when a check fails."""
import csv
import math
import os
import sys

from scipy import stats

from edbd_figures import Inputs, logged, study_points


def coverage(ensemble):
    return 3.0 if ensemble < 2 else float(stats.t.ppf(1.0 - 0.0027 / 2.0, ensemble - 1))


def validate(smk):
    inputs = Inputs(smk)
    rows = []

    def check(name, p, scalar, expected, allowance=0.0, k=None):
        value, error = p.scalar(scalar)
        k = coverage(p.ensemble) if k is None else k
        tolerance = k * error + allowance
        ok = math.isfinite(value) and abs(value - expected) <= tolerance
        rows.append([name, p.study, p.name, value, error, expected, tolerance, "pass" if ok else "FAIL"])

    points = study_points(smk.params.studies, inputs)
    free = sorted(points.get("free_particle", []), key=lambda p: float(p.param("system.packing_fraction")))
    if free:
        p = free[0]
        check("free D_t: D_t,long/D_0 = 1 - 2 phi (dilute limit)", p, "D_t_long_over_D0",
              p.state_point("D_t_long_over_D0_dilute_limit"))
        if p.param("dynamics.rule") == "smooth" and math.isfinite(float(p.param("dynamics.dt_r"))):
            check("free D_r: D_r/D_r,0 = 1 (smooth: exact)", p, "D_r_over_Dr0", 1.0)
    for p in points.get("smooth_phi_series", []):
        phi = float(p.param("system.packing_fraction"))
        if phi <= 0.45:
            cs = p.state_point("Z_carnahan_starling")
            check(f"Z at phi = {phi:g} against Carnahan-Starling", p, "compressibility_factor", cs,
                  allowance=p.state_point("Z_carnahan_starling_relative_accuracy") * cs, k=3.0)

    header = ["check", "study", "point", "measured", "standard_error", "expected", "tolerance", "result"]
    out = smk.output[0]
    tmp = out + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    os.replace(tmp, out)
    for r in rows:
        print(f"{r[7]}: {r[0]} ({r[1]}/{r[2]}): {r[3]:.5g} +- {r[4]:.2g}, expected {r[5]:.5g} within {r[6]:.2g}")
    failed = [r for r in rows if r[7] != "pass"]
    if not rows:
        sys.exit("validation: no checks configured (needs the free_particle or smooth_phi_series study)")
    if failed:
        os.rename(out, out.replace(".csv", ".failed.csv"))
        sys.exit(f"validation: {len(failed)} of {len(rows)} checks failed ({out.replace('.csv', '.failed.csv')})")


with logged(snakemake):  # noqa: F821 (provided by Snakemake's script directive)
    validate(snakemake)  # noqa: F821
