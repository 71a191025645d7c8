#!/usr/bin/env bash
# Sets everything up and runs the whole test suite, in four phases that each print their wall
# time: a Release build and every test; an ASan + UBSan build and its tests; a ThreadSanitizer
# build of the threaded code and its tests (label threads); the libFuzzer targets (clang), each
# on its committed corpus and then fuzzing for FUZZ_SECONDS (default 30) seconds.
set -euo pipefail
cd "$(dirname "$0")/.."

# Every test once, in parallel, except the real-time loopback tests (label realtime): those run
# alone afterwards. They are smoke tests whose assertions hold even when the host misses a
# deadline; the faults' exact outcomes are tested in simulated time.
run_ctest() {
  ctest --test-dir "$1" --output-on-failure -j"$(nproc)" -LE realtime
  ctest --test-dir "$1" --output-on-failure -L realtime
}
phase_start=0
phase() {
  phase_start=$SECONDS
  echo "== $1"
}
phase_end() {
  echo "== $1: $((SECONDS - phase_start)) s"
}

bash scripts/install-deps.sh
total_start=$SECONDS

phase "Release build and tests"
bash scripts/build.sh build
run_ctest build
phase_end "Release"

# The sanitizer build leaves out the whole-box tuning tests (tests/tune_slow, ~10^5 closed
# loops): tune's code is sanitized through the short cases of tests/tune. UBSan includes
# float-cast-overflow (a test checks that it reports). It is built without MPI (so without the
# `mpi` tests): under mpirun, OpenMPI 4.1 keeps ~120 kB in ~3 350 blocks per rank that
# LeakSanitizer reports as leaks (measured; a program that links it without mpirun does not); the
# sharing of runs among ranks is sanitized through an in-process Distribution (Distribution.*).
phase "AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
bash scripts/build.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPNEUMO_SANITIZE=ON \
  -DPNEUMO_BUILD_BENCHMARKS=OFF -DPNEUMO_SLOW_TESTS=OFF -DPNEUMO_MPI=OFF
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 run_ctest build-asan
phase_end "ASan + UBSan"

# Only the stages whose tests run threads are built (tests/CMakeLists.txt, PNEUMO_THREAD_TESTS_*),
# and only those tests are run.
phase "ThreadSanitizer build and tests (label threads)"
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPNEUMO_TSAN=ON -DPNEUMO_WERROR=ON \
  -DPNEUMO_BUILD_BENCHMARKS=OFF -DPNEUMO_SLOW_TESTS=OFF >/dev/null
cmake --build build-tsan -j"$(nproc)" --target \
  pneumo_validate_tests pneumo_tune_tests pneumo_synthesize_tests pneumo_runtime_tests
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
  ctest --test-dir build-tsan --output-on-failure -j"$(nproc)" -L threads
phase_end "ThreadSanitizer"

phase "libFuzzer targets: corpus, then ${FUZZ_SECONDS:-30} s each"
bash scripts/fuzz.sh "${FUZZ_SECONDS:-30}"
phase_end "Fuzz"

echo "== all phases: $((SECONDS - total_start)) s"
