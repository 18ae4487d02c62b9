#!/usr/bin/env bash
# README command 1: install the Debian packages, build (Release) and run the main job: the Snakemake
# workflow on its quick default config (config/config.yaml, about 15 minutes on 2 cores). Extra
# arguments go to snakemake, e.g. `bash scripts/run-main.sh --configfile config/tiny.yaml`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
snakemake -j2 "$@"
echo "main job done: figures in results/figures/ (index: results/README.md), checks in results/checks/validation.csv"
