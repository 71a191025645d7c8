#!/usr/bin/env bash
# Sets everything up and runs the whole test suite: a Release build, then an ASan + UBSan build.
set -euo pipefail
cd "$(dirname "$0")/.."

# Every test once, in parallel, except the real-time loopback tests (label realtime): those run
# alone afterwards. They are smoke tests whose assertions hold even when the host misses a
# deadline; the faults' exact outcomes are tested in simulated time.
run_ctest() {
  ctest --test-dir "$1" --output-on-failure -j"$(nproc)" -LE realtime
  ctest --test-dir "$1" --output-on-failure -L realtime
}
bash scripts/install-deps.sh
echo "== Release build and tests"
bash scripts/build.sh build
run_ctest build
# The sanitizer build leaves out the whole-box tuning tests (tests/tune_slow, ~10^5 closed
# loops): tune's code is sanitized through the short cases of tests/tune.
echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
bash scripts/build.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPNEUMO_SANITIZE=ON \
  -DPNEUMO_BUILD_BENCHMARKS=OFF -DPNEUMO_SLOW_TESTS=OFF
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 run_ctest build-asan
