#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz) and runs each one: first every input of its
# committed corpus fuzz/corpus/<target>/ once (must pass), then fuzzing for a fixed time.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 30)] [TARGET...]
# A crash, leak, timeout (5 s an input) or out-of-memory (2 GB) fails; the input that caused it is
# written to build-fuzz/artifacts/. Inputs found while fuzzing go to build-fuzz/corpus/<target>/
# (not the committed corpus: add a reproducer there by hand, with a test).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(log_reader_fuzz flow_reader_fuzz json_readers_fuzz bench_datagram_fuzz)

CC=${FUZZ_CC:-clang-14} CXX=${FUZZ_CXX:-clang++-14} cmake -S . -B build-fuzz \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPNEUMO_FUZZ=ON \
  -DPNEUMO_BUILD_TESTS=OFF -DPNEUMO_BUILD_BENCHMARKS=OFF ${FUZZ_CMAKE_ARGS:-} >/dev/null
cmake --build build-fuzz --target "${targets[@]}" -j"$(nproc)"

mkdir -p build-fuzz/artifacts
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for t in "${targets[@]}"; do
  bin=build-fuzz/fuzz/$t
  seeds=fuzz/corpus/$t
  log=build-fuzz/$t.log
  echo "-- $t: replaying $(ls "$seeds" | wc -l) corpus inputs"
  if ! "$bin" -timeout=5 -rss_limit_mb=2048 "$seeds"/* >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $t failed on its committed corpus"
    exit 1
  fi
  echo "-- $t: fuzzing for ${seconds} s"
  mkdir -p "build-fuzz/corpus/$t"
  if ! "$bin" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="build-fuzz/artifacts/$t-" "build-fuzz/corpus/$t" "$seeds" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $t failed (the input is in build-fuzz/artifacts/)"
    exit 1
  fi
  grep -E "stat::number_of_executed_units|stat::new_units_added|DONE" "$log" || true
done
