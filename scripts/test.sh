#!/usr/bin/env bash
# Sets everything up and runs the whole test suite: a Release build, then an ASan + UBSan build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
echo "== Release build and tests"
bash scripts/build.sh build
ctest --test-dir build --output-on-failure -j"$(nproc)"
echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
bash scripts/build.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPNEUMO_SANITIZE=ON \
  -DPNEUMO_BUILD_BENCHMARKS=OFF
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)"
