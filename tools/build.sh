#!/usr/bin/env bash
# Configures and builds Surveyor into ${BUILD_DIR:-build} (Release, -march=native unless SURVEYOR_NATIVE=OFF).
# Warnings are errors (SURVEYOR_WERROR) in CI (CI=true) or when SURVEYOR_WERROR=ON; see docs/QUALITY.md.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
werror=${SURVEYOR_WERROR:-OFF}
[[ ${CI:-} == true ]] && werror=ON
mkdir -p "$build_dir"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DSURVEYOR_WERROR="$werror" ${SURVEYOR_CMAKE_ARGS:-} \
  >"$build_dir/configure.log" 2>&1 || { cat "$build_dir/configure.log"; exit 1; }
cmake --build "$build_dir" -j "$(nproc)"
