#!/usr/bin/env bash
# Single figures build alone from an empty results folder on config/tiny.yaml (the README's
# one-figure command): each target runs only what its rule declares, and its script, in a minimal
# shadow directory, can read nothing else. By default the two figures of issue 10 that once read an
# undeclared theory curve.
# Usage: run_single_figures.sh <project root> <folder of the edbd programs> <output folder> [figure...]
set -euo pipefail
root=$1 programs=$2 out=$3
shift 3
figures=${*:-fig4_07_newtonian_energies fig4_10_newtonian_temperature_ratio}
TEST_NAME="single figures"
source "$(dirname "$0")/workflow_common.sh"
cd "$root"
out=$(results_folder "$out")
for f in $figures; do
  results="$out/$f"
  start=$SECONDS
  snakemake -j2 "$results/figures/$f.png" --configfile config/tiny.yaml --config "results=$results" "programs=$programs" \
    > "$out/$f.log" 2>&1 || { tail -30 "$out/$f.log" >&2; fail "$f alone from an empty results folder failed"; }
  for ext in png pdf txt; do
    [ -s "$results/figures/$f.$ext" ] || fail "missing or empty $results/figures/$f.$ext"
  done
  others=$(find "$results/figures" -name '*.png' ! -name "$f.png" | wc -l)
  [ "$others" = 0 ] || fail "building $f alone also made $others other figures"
  echo "single figures: $f built alone from an empty results folder in $((SECONDS - start)) s"
done
