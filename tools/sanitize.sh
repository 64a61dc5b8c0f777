#!/usr/bin/env bash
# tools/sanitize.sh [CTEST_ARGS...]: the sanitizer pass. Builds Surveyor with AddressSanitizer +
# UndefinedBehaviorSanitizer (SURVEYOR_SANITIZE=ON, -O1 -g1, asserts on, no benchmarks) into
# ${SANITIZE_BUILD_DIR:-build-asan} and runs the ctest suite there; any sanitizer report aborts its test.
# Tests labelled `no_sanitize` are skipped (docs/QUALITY.md says which and why).
#   SANITIZE_TARGETS  build only these targets (default: all)   SANITIZE_JOBS  parallelism (default nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${SANITIZE_BUILD_DIR:-build-asan}
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"
# halt_on_error: stop at the first report; detect_leaks: LeakSanitizer at exit. Suppressions name the
# third-party libraries whose leaks at exit are not ours (tools/lsan.supp).
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tools/lsan.supp:print_suppressions=0}
mkdir -p "$build_dir"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSURVEYOR_SANITIZE=ON -DSURVEYOR_BUILD_BENCH=OFF \
  ${SURVEYOR_CMAKE_ARGS:-} >"$build_dir/configure.log" 2>&1 || { cat "$build_dir/configure.log"; exit 1; }
targets=()
for t in ${SANITIZE_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build_dir" -j "${SANITIZE_JOBS:-$(nproc)}" "${targets[@]}"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" --timeout 600 --label-exclude no_sanitize "$@"
