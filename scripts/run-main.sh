#!/usr/bin/env bash
# README command 1: install the Debian packages, build (Release) and run the main job: an engine
# demonstration and a quick init -> equilibrate -> produce chain into results/quick-chain/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/src/tools/edbd-demo
out=results/quick-chain
mkdir -p "$out"
config=config/quick-chain.yaml
./build/src/tools/edbd-init --config "$config" --output "$out/init.h5"
./build/src/tools/edbd-equilibrate --config "$config" --input "$out/init.h5" --output "$out/equilibrated.h5"
./build/src/tools/edbd-produce --config "$config" --input "$out/equilibrated.h5" --output "$out/trajectory.h5md"
echo "main job done: $out/{init.h5,equilibrated.h5,trajectory.h5md}"
