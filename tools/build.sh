#!/usr/bin/env bash
# Configures and builds Surveyor into ${BUILD_DIR:-build} (Release, -march=native unless SURVEYOR_NATIVE=OFF).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
mkdir -p "$build_dir"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${SURVEYOR_CMAKE_ARGS:-} >"$build_dir/configure.log" 2>&1 \
  || { cat "$build_dir/configure.log"; exit 1; }
cmake --build "$build_dir" -j "$(nproc)"
