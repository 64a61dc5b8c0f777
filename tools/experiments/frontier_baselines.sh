#!/usr/bin/env bash
# Reproduces the frontier-baseline tables of docs/RESULTS.md: cost-utility vs nearest frontier on 100
# held-out d1 and d2 maps (seed 1000, disjoint from training seeds 1-99 and tuning seeds 100-199) at 98%
# and 85% exposure. Writes JSON runs and compare tables to out/baselines/.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin/surveyor
out=out/baselines
mkdir -p "$out"
for kind in d1 d2; do
  $bin maps generate --kind $kind --count 100 --seed 1000 --out "$out/${kind}_eval.mapset"
  $bin maps stats "$out/${kind}_eval.mapset" > "$out/${kind}_eval.stats.txt"
  for target in 0.98 0.85; do
    for planner in frontier nearest; do
      $bin eval --maps "$out/${kind}_eval.mapset" --planner $planner --target $target \
        --json "$out/${kind}_${target}_${planner}.json" | tee "$out/${kind}_${target}_${planner}.txt"
    done
    $bin eval --compare "$out/${kind}_${target}_frontier.json" "$out/${kind}_${target}_nearest.json" \
      | tee "$out/${kind}_${target}_compare.txt"
  done
done
