# Shared by the workflow tests (source it): fail and results_folder.

# fail MESSAGE: one line on stderr, prefixed with the test's name ($TEST_NAME), and exit 1.
fail() { echo "$TEST_NAME: $*" >&2; exit 1; }

# results_folder OUT (in the project root): empties OUT and prints it relative to the root. The
# script jobs run in minimal shadow directories, and Snakemake shadows only paths
# relative to the project: a folder outside it stays absolute (and gets no shadow directories).
results_folder() {
  rm -rf "$1" && mkdir -p "$1" || fail "cannot make $1"
  local out
  out=$(realpath --relative-to=. "$1")
  case $out in ../*) out=$(realpath "$out"); echo "$TEST_NAME: results outside the project ($out): no shadow directories" >&2 ;; esac
  echo "$out"
}
