#!/usr/bin/env bash
# The main job on a fresh machine: install, build, generate a small d1 map set, run the frontier
# planners on it, print the paper-style comparison table and write path figures to out/quickstart/.
set -euo pipefail
cd "$(dirname "$0")/.."
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"
bash tools/install_deps.sh
bash tools/build.sh
out=out/quickstart
mkdir -p "$out"
bin=build/bin/surveyor
$bin maps generate --kind d1 --count 20 --seed 1000 --out "$out/d1_eval.mapset"
$bin maps stats "$out/d1_eval.mapset"
for planner in frontier nearest; do
  $bin eval --maps "$out/d1_eval.mapset" --planner "$planner" --target 0.98 --json "$out/$planner.json" \
    --paths "$out/paths_$planner"
done
$bin eval --compare "$out/frontier.json" "$out/nearest.json"
echo "path figures: $out/paths_frontier/ and $out/paths_nearest/"
