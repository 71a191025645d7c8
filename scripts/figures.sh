#!/usr/bin/env bash
# Regenerates the README's figures in docs/ from the sample data: identify's fit on the held-out
# 47 kg log, and validate's report of the gains tuned for the gentle trajectory over the 15-50 kg
# envelope (as in the README's tune example). The figures are the ones `--plot` and `--report`
# write, re-rendered small (gnuplot -e 'png_scale=0.8'); optipng shrinks them when it is installed.
# Usage: scripts/figures.sh [BUILD_DIR]   (an existing build, default build/; about a minute)
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
build=$(cd "${1:-build}" && pwd)
pneumo="$build/apps/pneumo"
[ -x "$pneumo" ] || { echo "figures.sh: no $pneumo: build first (scripts/build.sh)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p docs

# identify: run from the repository so that the titles name the logs as data/logs/...
"$pneumo" identify data/logs/tracking_17kg.csv data/logs/tracking_27kg.csv --initial data/nominal_model.json \
  --flow data/flow_bench_P.csv data/flow_bench_N.csv --validate-on data/logs/tracking_47kg_validation.csv \
  --plot "$work/identify" -o "$work/model.json" >/dev/null 2>&1
(cd "$work/identify" && gnuplot -e 'png_scale=0.8' heldout1_pressures.gp flow_P.gp)
cp "$work/identify/heldout1_pressures.png" docs/identify_heldout_pressures.png
cp "$work/identify/flow_P.png" docs/identify_flow_P.png

# tune and validate: run in the work directory so that the titles name gains_gentle.json alone.
(
  cd "$work"
  # Exit 1 is a failing validation, which the figures then show; 2 is an error.
  "$pneumo" tune "$repo/data/identified_model.json" --box "$repo/data/identified_box.json" \
    --trajectory "$repo/data/trajectory_gentle.json" --mass-range 15:50 -o gains_gentle.json >/dev/null 2>&1 \
    || [ $? -eq 1 ]
  "$pneumo" validate gains_gentle.json --no-write --report report >/dev/null 2>&1 || [ $? -eq 1 ]
  cd report && gnuplot -e 'png_scale=0.8' plots.gp
)
for figure in position_vs_time error_vs_time control_vs_time hist_max_error max_error_vs_mass; do
  cp "$work/report/$figure.png" "docs/validate_$figure.png"
done

if command -v optipng >/dev/null; then optipng -quiet -o2 docs/*.png; fi
ls -l docs/*.png
