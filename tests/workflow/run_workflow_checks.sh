#!/usr/bin/env bash
# Fast checks of the Snakemake workflow (seconds; dry runs and one failing job on config/tiny.yaml):
#   1. `snakemake --lint` reports nothing but the recommendation of a conda environment or
#      container per rule (the dependencies come from Debian, scripts/install-deps.sh);
#   2. a job that fails prints the program's one-line error, which is also in the job's log;
#   3. a bad parameter anywhere in the config (defaults, study parameters, a vary value, a point)
#      stops `snakemake -n` before any job with one line naming the study, the point, the key
#      and the value (edbd-config checks every point against the programs' registry);
#   4. each job gets the parameters its stage reads (edbd-config --stages): a configured
#      equilibrate.q6_cutoff_sigma reaches the analyses, and no other stage reads analyse.*;
#   5. the cost model (workflow/cost_model.yaml) is within a factor 2 of every recorded job of the
#      quick config (workflow/cost_measurements.csv: CPU time of the job's log), and every shell
#      job of a dry run carries its estimate.
# Usage: run_workflow_checks.sh <project root> <folder of the edbd programs> <output folder>
set -euo pipefail
root=$1 programs=$2 out=$3
TEST_NAME="workflow checks"
source "$(dirname "$0")/workflow_common.sh"
cd "$root"
out=$(results_folder "$out")
tiny() { snakemake --configfile config/tiny.yaml --config "results=$out" "programs=$programs" "$@"; }
# A copy of config/tiny.yaml with changes: edit FILE PLACE KEY=VALUE..., PLACE is defaults,
# <study> (its parameters) or <study>.vary (VALUE appended to the key's list).
edit() {
  /usr/bin/python3 -c '
import sys, yaml
out, place, changes = sys.argv[1], sys.argv[2], sys.argv[3:]
c = yaml.safe_load(open("config/tiny.yaml"))
for change in changes:
    key, value = change.split("=", 1)
    value = yaml.safe_load(value)
    if place == "defaults":
        c["defaults"][key] = value
    elif place.endswith(".vary"):
        c["studies"][place[:-5]]["vary"][key].append(value)
    else:
        c["studies"][place]["parameters"][key] = value
yaml.safe_dump(c, open(out, "w"), sort_keys=False)' "$@"
}

# 1. Lint.
tiny --lint json > "$out/lint.json" 2> "$out/lint.err" || true
/usr/bin/python3 -c '
import json, sys
allowed = "Specify a conda environment or container for each rule."
try:
    report = json.load(open(sys.argv[1]))
except ValueError:
    sys.exit("workflow checks: snakemake --lint printed no JSON report:\n" + open(sys.argv[2]).read())
found = [(item["for"].get("rule") or item["for"].get("snakefile"), lint["title"])
         for kind in ("snakefiles", "rules") for item in report[kind] for lint in item["lints"]]
bad = [f for f in found if f[1] != allowed]
for where, title in bad:
    print(f"workflow checks: lint: {where}: {title}", file=sys.stderr)
if bad:
    sys.exit(1)
print(f"workflow checks: lint: {len({w for w, _ in found})} rules, nothing but the conda/container recommendation")
' "$out/lint.json" "$out/lint.err"

# 2. A failing job (equilibration that cannot finish in 5 time units at phi = 0.45): its one-line
# error is printed and is in its log.
edit "$out/failing.yaml" smooth_phi_series equilibrate.max_time=5 equilibrate.check_interval=5
if snakemake -j1 "$out/failing/smooth_phi_series/packing_fraction-0.45/analysis.h5" --configfile "$out/failing.yaml" \
  --config "results=$out/failing" "programs=$programs" > "$out/failing.log" 2>&1; then
  fail "an equilibration that cannot finish did not fail"
fi
line=$(grep -m1 '^edbd-equilibrate: error: ' "$out/failing.log") || { tail -30 "$out/failing.log" >&2; fail "the failing job's error line was not printed"; }
log=$(echo "$line" | sed -n 's/.*(log: \(.*\))$/\1/p')
[ -s "$log" ] || fail "the error line names no log file: $line"
grep -q '^edbd-equilibrate: error: not equilibrated' "$log" || fail "the job's log $log lacks the error line"
echo "workflow checks: a failing job prints its error and has it in its log: $line"

# 3. Bad parameters: snakemake -n fails with one line (study, point, key, value) before any job.
bad() {  # bad NAME EXPECTED-FRAGMENT... (the config is $out/NAME.yaml)
  local name=$1
  shift
  local start=$SECONDS
  if tiny -n --configfile "$out/$name.yaml" > "$out/$name.log" 2>&1; then fail "$name: the dry run passed"; fi
  [ "$(wc -l < "$out/$name.log")" = 1 ] || { cat "$out/$name.log" >&2; fail "$name: not one line"; }
  for fragment in "$@"; do
    grep -qF -- "$fragment" "$out/$name.log" || { cat "$out/$name.log" >&2; fail "$name: no '$fragment' in the error"; }
  done
  echo "workflow checks: $name stops the dry run in $((SECONDS - start)) s: $(cat "$out/$name.log")"
}
edit "$out/vary-phi.yaml" smooth_phi_series.vary system.packing_fraction=0.8
bad vary-phi "study smooth_phi_series, point packing_fraction-0.8" "system.packing_fraction = 0.8"
edit "$out/typo.yaml" free_particle system.packing_fractoin=0.1
bad typo "study free_particle, point packing_fraction-0.001" "system.packing_fractoin = 0.1" \
  "did you mean 'system.packing_fraction'"
edit "$out/rule.yaml" brownian_friction dynamics.rule=lodung
bad rule "study brownian_friction, point friction-0" "dynamics.rule = lodung"
edit "$out/fcc.yaml" defaults system.n_particles=1000 init.method=fcc
bad fcc "study free_particle, point packing_fraction-0.001" "system.n_particles: N = 1000" "init.method = fcc"

# 4. Each job gets what its stage reads.
edit "$out/q6.yaml" defaults equilibrate.q6_cutoff_sigma=1.3
tiny -n -p --configfile "$out/q6.yaml" > "$out/q6.log" 2>&1 || { tail -20 "$out/q6.log" >&2; fail "q6 dry run failed"; }
analyses=$(grep -c -- 'edbd-analyse --config .*--set=equilibrate.q6_cutoff_sigma=1.3 ' "$out/q6.log" || true)
[ "$analyses" -gt 0 ] || fail "equilibrate.q6_cutoff_sigma does not reach the analyses"
others=$({ grep -E 'edbd-(init|produce|theory) .*--set=equilibrate\.|edbd-(init|equilibrate|produce) .*--set=analyse\.' "$out/q6.log" || true; } | wc -l)
[ "$others" = 0 ] || fail "$others jobs get parameters their stage does not read"
echo "workflow checks: equilibrate.q6_cutoff_sigma reaches all $analyses analyses; no stage gets a section it does not read"

# 5. The cost model against the recorded jobs, and every shell job's estimate in a dry run.
/usr/bin/python3 workflow/scripts/calibrate_cost.py check workflow/cost_measurements.csv workflow/cost_model.yaml quick \
  || fail "the cost model is off by more than a factor 2 for a recorded job"
shell_jobs=$(grep -cE '^(rule|localrule) (init|equilibrate|produce|produce_segment|analyse|theory_point|theory_cooling|theory_global):' "$out/q6.log" || true)
estimated=$(grep -c 'edbd workflow: job work {' "$out/q6.log" || true)
[ "$shell_jobs" -gt 0 ] && [ "$estimated" = "$shell_jobs" ] || fail "$estimated cost estimates for $shell_jobs shell jobs"
echo "workflow checks: all $shell_jobs shell jobs of the dry run carry a cost estimate: $(/usr/bin/python3 workflow/scripts/calibrate_cost.py estimate "$out/q6.log" | tail -1)"
