#!/usr/bin/env bash
# Sets everything up and runs the main job on the sample data in data/: the whole pipeline
# (identify -> synthesize -> tune -> validate) on the virtual rig's logs with a 15-50 kg payload
# envelope, the tuned gains on the virtual rig, then the runtime controller on the in-process
# virtual bench. The pipeline's verdict is printed; a FAIL verdict is a result, not an
# error of this script.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
echo "building (about 9 minutes on 2 cores the first time; output in build/build.log) ..."
mkdir -p build
bash scripts/build.sh build >build/build.log 2>&1 || { tail -n 40 build/build.log; exit 1; }
mkdir -p out
set -x
build/apps/pneumo pipeline data/logs/tracking_17kg.csv data/logs/tracking_27kg.csv \
  --initial data/nominal_model.json --flow data/flow_bench_P.csv data/flow_bench_N.csv \
  --validate-on data/logs/tracking_47kg_validation.csv \
  --trajectory data/trajectory_gentle.json --mass-range 15:50 --runs 1000 -o out/pipeline \
  || echo "pipeline exit code $? (1: no gains pass over the whole box; see above)"
# The tuned gains on the virtual rig, whose physics the model never saw, at three payloads.
for mass in 17 27 47; do
  build/apps/pneumo simulate out/pipeline/gains.json --plant rig --mass "${mass}" \
    --log "out/closed_loop_rig_${mass}kg.csv"
done
# The runtime controller loads them as they are (validated, so no --allow-unverified).
build/apps/pneumo-run out/pipeline/gains.json --bench sim --log out/bench_run.csv
