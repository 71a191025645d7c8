#!/usr/bin/env bash
# Strong scaling of pneumo validate on this machine: the same validation (same runs, same seed,
# the same validation block) by 1 process x 1 and 2 threads and, when pneumo has MPI, by
# mpirun -n 2 x 1 and 2 threads. Prints runs/s and runs/s per core used. Usage:
#   benchmarks/validate_scaling.sh [BUILD_DIR] [RUNS]      (defaults: build, 4000)
set -euo pipefail
build=${1:-build}
runs=${2:-4000}
pneumo="$(cd "$build" && pwd)/apps/pneumo"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
gains="$(cd "$(dirname "$0")/.." && pwd)/data/gains_hand_tuned.json"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cores=$(nproc)
total=$((runs + 129))
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) (other work on the machine slows every row alike)"
echo "pneumo validate $(basename "$gains") --runs $runs ($total closed loops, paper trajectory 4.56 s, model plant) on $cores cores"
# runs/s is what a user waits for; runs per CPU second (user + sys of every process) is the cost
# per core, which a loaded machine does not change much.
printf "%-28s %6s %8s %9s %8s %14s\n" "processes x threads" "cores" "wall s" "runs/s" "CPU s" "runs/CPU s"
one() {  # label ranks threads command...
  local label=$1 ranks=$2 threads=$3
  shift 3
  cp "$gains" "$work/g.json"
  local TIMEFORMAT='%R %U %S' times
  # The hand-tuned gains fail Table I's box: exit 1.
  times=$( { time "$@" >"$work/out.txt" 2>&1 || true; } 2>&1 )
  grep -q "verdict:" "$work/out.txt" || { cat "$work/out.txt"; exit 1; }
  local used=$((ranks * threads))
  [ "$used" -gt "$cores" ] && used=$cores
  # mpirun's ranks are not all its waited children: their CPU time is not counted (-).
  echo "$times" | awk -v l="$label" -v c="$used" -v n="$total" -v r="$ranks" \
    '{ if (r > 1) printf "%-28s %6d %8.2f %9.0f %8s %14s\n", l, c, $1, n / $1, "-", "-";
       else printf "%-28s %6d %8.2f %9.0f %8.2f %14.0f\n", l, c, $1, n / $1, $2 + $3, n / ($2 + $3) }'
  python3 -c 'import hashlib, json, sys
b = json.load(open(sys.argv[1]))["validation"]; b.pop("threads")
print(hashlib.sha256(json.dumps(b, sort_keys=True).encode()).hexdigest()[:16])' "$work/g.json" >>"$work/blocks"
}
one "1 x 1" 1 1 "$pneumo" validate "$work/g.json" --runs "$runs" --threads 1
one "1 x 2" 1 2 "$pneumo" validate "$work/g.json" --runs "$runs" --threads 2
if ldd "$pneumo" | grep -q libmpi && command -v mpirun >/dev/null; then
  # Wall time includes mpirun's start (about 1-3 s here): larger jobs amortize it.
  one "mpirun -n 2 x 1" 2 1 mpirun -n 2 --oversubscribe "$pneumo" validate "$work/g.json" --runs "$runs" --threads 1
  one "mpirun -n 2 x 2 (4 > cores)" 2 2 mpirun -n 2 --oversubscribe "$pneumo" validate "$work/g.json" --runs "$runs" --threads 2
fi
echo "validation blocks (sha256, less the threads field they record): one line means identical"
sort "$work/blocks" | uniq -c
