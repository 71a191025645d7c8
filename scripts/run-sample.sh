#!/usr/bin/env bash
# Sets everything up and runs the main job on the sample data in data/:
# the virtual rig records an experiment, then the sample gains run in closed loop on the paper's
# trajectory, on the nominal model and on the virtual rig, and print their metrics.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build >/dev/null
mkdir -p out
set -x
build/apps/pneumo-rig record --experiment tracking --duration 30 --seed 1 -o out/tracking_27kg.csv
build/apps/pneumo simulate data/gains_hand_tuned.json --plant model
build/apps/pneumo simulate data/gains_hand_tuned.json --plant rig --log out/closed_loop_rig.csv
