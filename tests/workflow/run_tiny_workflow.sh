#!/usr/bin/env bash
# The Snakemake workflow end to end on config/tiny.yaml (a few minutes on 2 cores), into a
# results folder of its own: every figure of the workflow's manifest (results/figures/index.csv)
# is made and exists (PNG, PDF, caption), the validation of the key numbers passed (free D_t and D_r, Z against
# Carnahan-Starling; the validation job fails the workflow otherwise), a second run has nothing to
# do, and a new friction value in the config runs only its own production and analysis.
# Usage: run_tiny_workflow.sh <project root> <folder of the edbd programs> <output folder>
set -euo pipefail
root=$1 programs=$2 out=$3
TEST_NAME="workflow test"
source "$(dirname "$0")/workflow_common.sh"
cd "$root"
out=$(results_folder "$out")
run() { snakemake -j2 --configfile config/tiny.yaml --config "results=$out" "programs=$programs" "$@"; }

run --quiet > "$out/first-run.log" 2>&1 || { tail -40 "$out/first-run.log" >&2; fail "the tiny workflow failed"; }

# The workflow's figure manifest: the tiny config configures every study, so every figure is made.
index="$out/figures/index.csv"
[ -s "$index" ] || fail "no figure manifest $index"
n=$(/usr/bin/python3 -c '
import csv, os, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows:
    if r["made"] != "yes":
        sys.exit("figure %s not made (missing studies: %s)" % (r["figure"], r["missing_studies"]))
    for f in r["files"].split():
        if not os.path.exists(f) or os.path.getsize(f) == 0:
            sys.exit("missing or empty figure file " + f)
print(len(rows))' "$index") || fail "figure manifest check failed"
[ "$n" -gt 0 ] || fail "no figures in $index"
echo "workflow test: all $n figures of the manifest present (png, pdf, caption)"

[ -s "$out/checks/validation.csv" ] || fail "no validation table"
if grep -q ',FAIL$' "$out/checks/validation.csv"; then fail "a validation check failed"; fi
checks=$(($(wc -l < "$out/checks/validation.csv") - 1))
[ "$checks" -ge 3 ] || fail "only $checks validation checks"
echo "workflow test: $checks key-number checks passed:"
/usr/bin/python3 -c '
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    print("  %s: %s: %.5g +- %.2g, expected %.5g" % (r["result"], r["check"], float(r["measured"]),
          float(r["standard_error"]), float(r["expected"])))' "$out/checks/validation.csv"

run -n > "$out/second-run.log" 2>&1 || fail "dry run after the first run failed"
grep -q "Nothing to be done" "$out/second-run.log" || { cat "$out/second-run.log" >&2; fail "a second run would redo jobs"; }
echo "workflow test: a second run has nothing to do"

# One more friction value in the Newtonian Coulomb series: only that branch runs (2 seeds).
/usr/bin/python3 -c '
import sys, yaml
c = yaml.safe_load(open("config/tiny.yaml"))
c["studies"]["newtonian_coulomb"]["vary"]["dynamics.friction"].append(0.3)
yaml.safe_dump(c, open(sys.argv[1], "w"), sort_keys=False)' "$out/extended.yaml"
snakemake -n -j2 --configfile "$out/extended.yaml" --config "results=$out" "programs=$programs" > "$out/extended.log" 2>&1 \
  || { cat "$out/extended.log" >&2; fail "dry run of the extended config failed"; }
count() { awk -v r="$1" '$1 == r {print $2}' "$out/extended.log" | head -1; }
for r in init equilibrate; do
  [ -z "$(count $r)" ] || fail "adding a friction value reruns $r ($(count $r) jobs): the state must be shared"
done
[ "$(count produce)" = "2" ] || fail "expected 2 new production runs (2 seeds), got '$(count produce)'"
[ "$(count analyse)" = "1" ] || fail "expected 1 new analysis, got '$(count analyse)'"
echo "workflow test: a new friction value runs only its branch ($(count produce) productions, $(count analyse) analysis)"

# An analysis parameter reruns analyses (and what follows) but no simulation; a progress interval
# reruns nothing.
/usr/bin/python3 -c '
import sys, yaml
c = yaml.safe_load(open("config/tiny.yaml"))
c["defaults"]["analyse.rdf_bin_sigma"] = 0.03
yaml.safe_dump(c, open(sys.argv[1], "w"), sort_keys=False)
c = yaml.safe_load(open("config/tiny.yaml"))
c["defaults"]["run.progress_interval_s"] = 7
yaml.safe_dump(c, open(sys.argv[2], "w"), sort_keys=False)' "$out/analysis-change.yaml" "$out/progress-change.yaml"
snakemake -n -j2 --configfile "$out/analysis-change.yaml" --config "results=$out" "programs=$programs" > "$out/extended.log" 2>&1 \
  || { cat "$out/extended.log" >&2; fail "dry run of the analysis change failed"; }
for r in init equilibrate produce; do
  [ -z "$(count $r)" ] || fail "an analysis parameter reruns $r ($(count $r) jobs)"
done
[ -n "$(count analyse)" ] || fail "an analysis parameter reruns no analysis"
snakemake -n -j2 --configfile "$out/progress-change.yaml" --config "results=$out" "programs=$programs" > "$out/progress.log" 2>&1 \
  || { cat "$out/progress.log" >&2; fail "dry run of the progress change failed"; }
grep -q "Nothing to be done" "$out/progress.log" || { cat "$out/progress.log" >&2; fail "a progress interval reruns jobs"; }
snakemake -n -j2 --configfile config/tiny.yaml --config "results=$out" "programs=$programs" > /dev/null 2>&1  # settings file back
echo "workflow test: an analysis parameter reruns $(count analyse) analyses and no simulation; a progress interval nothing"

# Production in 3 checkpointed segments (batch wall-time limits) gives the same analysis, number
# for number, as one job.
point=free_particle/packing_fraction-0.05
snakemake "$out/segmented/$point/analysis.h5" -j2 --configfile config/tiny.yaml \
  --config "results=$out/segmented" "programs=$programs" segments=3 > "$out/segmented.log" 2>&1 || { tail -30 "$out/segmented.log" >&2; fail "segmented run failed"; }
ls "$out/segmented/$point/seed-1/segment-2.done" > /dev/null || fail "no segment markers"
/usr/bin/python3 -c '
import sys, h5py
a, b = (h5py.File(p, "r")["scalars"] for p in sys.argv[1:3])
diff = [k for k in a if a[k].attrs["value"] != b[k].attrs["value"] and a[k].attrs["value"] == a[k].attrs["value"]]
sys.exit(f"segmented production changes {diff}" if diff else 0)' "$out/$point/analysis.h5" "$out/segmented/$point/analysis.h5" \
  || fail "segmented and single-job production differ"
echo "workflow test: production in 3 segments gives bitwise the same analysis as one job"

# A curve dropped into the reference folder is overlaid and cited (a synthetic test fixture in a
# copy of the folder, never real data); a malformed one stops the workflow with one line naming
# the file and the field.
ref="$out/reference" bad="$out/reference-bad"
cp -r analysis/reference "$ref"
/usr/bin/python3 -c '
import sys, yaml
path, bad = sys.argv[1], sys.argv[2]
c = yaml.safe_load(open(path))
c["curves"] = [{"id": "fixture", "quantity": "D_t_long_over_D0", "x_quantity": "packing_fraction",
                "label": "TEST FIXTURE (synthetic)", "units": {"x": "dimensionless", "y": "dimensionless"},
                "conditions": {}, "origin": "digitised", "how_obtained": "synthetic workflow test fixture",
                "x": [0.1, 0.3], "y": [0.8, 0.5]}]
yaml.safe_dump(c, open(path, "w"), sort_keys=False)
c["curves"][0]["y"] = [0.8]
yaml.safe_dump(c, open(bad, "w"), sort_keys=False)' "$ref/lange_2009.yaml" "$out/bad_lange.yaml"
snakemake "$out/figures/fig4_16_translational_diffusion.txt" -j2 --configfile config/tiny.yaml \
  --config "results=$out" "programs=$programs" "reference=$ref" > "$out/reference.log" 2>&1 \
  || { tail -30 "$out/reference.log" >&2; fail "figure with a dropped-in reference curve failed"; }
grep -q "TEST FIXTURE (synthetic): E. Lange" "$out/figures/fig4_16_translational_diffusion.txt" \
  || fail "the dropped-in curve is not cited in the caption"
if grep -q "No matching curve data of Lange" "$out/figures/fig4_16_translational_diffusion.txt"; then
  fail "the caption says no Lange curve although one was drawn"
fi
cp -r analysis/reference "$bad" && cp "$out/bad_lange.yaml" "$bad/lange_2009.yaml"
if snakemake -n --configfile config/tiny.yaml --config "results=$out" "programs=$programs" "reference=$bad" \
  > "$out/reference-bad.log" 2>&1; then fail "a malformed reference file was accepted"; fi
grep -q "reference-bad/lange_2009.yaml: curves\[0\].y: " "$out/reference-bad.log" \
  || { cat "$out/reference-bad.log" >&2; fail "the malformed file's error does not name the file and the field"; }
echo "workflow test: dropped-in reference curve drawn and cited; malformed file: $(grep -o 'lange_2009.yaml: curves.*' "$out/reference-bad.log" | head -1)"
