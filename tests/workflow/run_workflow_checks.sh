#!/usr/bin/env bash
# Fast checks of the Snakemake workflow (seconds; dry runs and one failing job on config/tiny.yaml):
#   1. `snakemake --lint` reports nothing but the recommendation of a conda environment or
#      container per rule (the dependencies come from Debian, scripts/install-deps.sh);
#   2. a job that fails prints the program's one-line error, which is also in the job's log.
# Usage: run_workflow_checks.sh <project root> <folder of the edbd programs> <output folder>
set -euo pipefail
root=$1 programs=$2 out=$3
cd "$root"
rm -rf "$out"
mkdir -p "$out"
out=$(realpath --relative-to=. "$out")
case $out in ../*) out=$(realpath "$out") ;; esac
fail() { echo "workflow checks: $*" >&2; exit 1; }
tiny() { snakemake --configfile config/tiny.yaml --config "results=$out" "programs=$programs" "$@"; }
# A copy of config/tiny.yaml with one study's parameters changed: edit KEY=VALUE... > FILE
edit() {
  /usr/bin/python3 -c '
import sys, yaml
study, out, changes = sys.argv[1], sys.argv[2], sys.argv[3:]
c = yaml.safe_load(open("config/tiny.yaml"))
for change in changes:
    key, value = change.split("=", 1)
    c["studies"][study]["parameters"][key] = yaml.safe_load(value)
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
edit smooth_phi_series "$out/failing.yaml" equilibrate.max_time=5 equilibrate.check_interval=5
if snakemake -j1 "$out/failing/smooth_phi_series/packing_fraction-0.45/analysis.h5" --configfile "$out/failing.yaml" \
  --config "results=$out/failing" "programs=$programs" > "$out/failing.log" 2>&1; then
  fail "an equilibration that cannot finish did not fail"
fi
line=$(grep -m1 '^edbd-equilibrate: error: ' "$out/failing.log") || { tail -30 "$out/failing.log" >&2; fail "the failing job's error line was not printed"; }
log=$(echo "$line" | sed -n 's/.*(log: \(.*\))$/\1/p')
[ -s "$log" ] || fail "the error line names no log file: $line"
grep -q '^edbd-equilibrate: error: not equilibrated' "$log" || fail "the job's log $log lacks the error line"
echo "workflow checks: a failing job prints its error and has it in its log: $line"
