#!/usr/bin/env bash
# README command 1: install the Debian packages, build (Release) and run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/src/tools/edbd-demo
