#!/usr/bin/env bash
# Regenerates the virtual rig's data files from a build directory (default: build):
#   data/regenerate.sh [BUILD_DIR]      e.g. from the repository root: data/regenerate.sh build
# Every file is deterministic for its seed; rerunning gives byte-identical files.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${1:-build}"  # relative to the current directory
rig="$(cd "${build}" 2>/dev/null && pwd)/apps/pneumo-rig"
if [[ ! -x "${rig}" ]]; then
  echo "regenerate.sh: ${rig} not found; build the pneumo-rig target first" >&2
  exit 2
fi
cd "${here}"
mkdir -p logs

"${rig}" defaults -o rig_default.json
"${rig}" nominal-model --rig rig_default.json -o nominal_model.json
"${rig}" record --experiment tracking --rig rig_default.json --seed 1 --duration 20 \
  -o logs/tracking_27kg.csv
"${rig}" record --experiment tracking --rig rig_default.json --mass 17 --seed 2 --duration 15 \
  -o logs/tracking_17kg.csv
"${rig}" record --experiment tracking --rig rig_default.json --mass 47 --seed 3 --duration 15 \
  -o logs/tracking_47kg_validation.csv
"${rig}" flow --valve P --rig rig_default.json --seed 1 -o flow_bench_P.csv
"${rig}" flow --valve N --rig rig_default.json --seed 1 -o flow_bench_N.csv

# The model and box identified from the sample logs (what `pneumo pipeline` identifies; the fit
# records its solver time, so these two differ from run to run in that number only): the
# tune tests and benchmark start from them.
pneumo="$(cd "$(dirname "${rig}")" && pwd)/pneumo"
# Dead volumes fixed at the datasheet's (the rig's own 1e-5 m^3), identify's default, said
# explicitly: --dead-volumes auto estimates them here 12-15 % high, with k 1.207.
"${pneumo}" identify logs/tracking_17kg.csv logs/tracking_27kg.csv --initial nominal_model.json \
  --flow flow_bench_P.csv flow_bench_N.csv --dead-volumes fixed \
  --box-out identified_box.json -o identified_model.json >/dev/null
