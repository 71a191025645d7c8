#!/usr/bin/env bash
# Sets everything up and runs the main job on the sample data in data/: the whole pipeline
# (identify -> synthesize -> validate) on the virtual rig's logs, then the runtime controller on the
# in-process virtual bench. The pipeline's verdict is printed; a FAIL verdict is a result, not an
# error of this script.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build >/dev/null
mkdir -p out
set -x
build/apps/pneumo pipeline data/logs/tracking_17kg.csv data/logs/tracking_27kg.csv \
  --initial data/nominal_model.json --flow data/flow_bench_P.csv data/flow_bench_N.csv \
  --validate-on data/logs/tracking_47kg_validation.csv \
  --trajectory data/trajectory_gentle.json --runs 200 -o out/pipeline \
  || echo "pipeline exit code $? (1: a step found no good answer or the spec failed; see above)"
build/apps/pneumo simulate data/gains_hand_tuned.json --plant rig --log out/closed_loop_rig.csv
build/apps/pneumo-run data/gains_hand_tuned.json --bench sim --allow-unverified --log out/bench_run.csv
