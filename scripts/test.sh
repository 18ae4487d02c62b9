#!/usr/bin/env bash
# README command 2: build (Release) and run the whole test suite through CTest.
# --quick: only the tests without the CTest label "slow" (the development loop; the full suite
# runs before every landing and in CI).
set -euo pipefail
cd "$(dirname "$0")/.."
only=()
if [ "${1:-}" = "--quick" ]; then only=(-LE slow); fi
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" "${only[@]}"
