#!/usr/bin/env bash
# The whole test suite: install what is missing, build, run every test (unit + integration) with ctest.
# DDS traffic stays on loopback: ctest sets CYCLONEDDS_URI for every test, and so do we for anything else.
set -euo pipefail
cd "$(dirname "$0")/.."
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"
bash tools/install_deps.sh
bash tools/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" --timeout 300
