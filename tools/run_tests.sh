#!/usr/bin/env bash
# The whole test suite: install what is missing, build, run every test (unit + integration) with ctest,
# then the quality gates of docs/QUALITY.md: the format check and the sanitizer pass (an ASan + UBSan build
# running the same suite). DDS traffic stays on loopback: ctest sets CYCLONEDDS_URI for every test, and so
# do we for anything else. SURVEYOR_SKIP_SANITIZE=1 skips the sanitizer pass locally; CI=true always runs it.
# Each stage prints its duration ("stage NAME: Ns").
set -euo pipefail
cd "$(dirname "$0")/.."
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"
stage() {
  local name=$1 start=$SECONDS rc=0
  shift
  "$@" || rc=$?
  if ((rc)); then
    echo "stage $name: FAILED (exit $rc) after $((SECONDS - start))s"
    exit "$rc"
  fi
  echo "stage $name: $((SECONDS - start))s"
}
stage deps bash tools/install_deps.sh
stage format bash tools/format.sh --check
stage build bash tools/build.sh
stage test ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" --timeout 300
if [[ ${CI:-} == true || ${SURVEYOR_SKIP_SANITIZE:-0} != 1 ]]; then
  stage sanitize bash tools/sanitize.sh
fi
echo "stage total: ${SECONDS}s"
