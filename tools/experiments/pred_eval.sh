#!/usr/bin/env bash
# Reproduces the frontier+pred tables of docs/RESULTS.md: the cost-utility frontier planner on the map
# predictor's synthesised map against the frontier planner, on the 100 held-out maps (seed 1000) at 98% and
# 85%, with the exposure counting confidently predicted cells (docs/PREDICTOR.md). Writes JSON runs, the
# summaries and the compare tables to out/pred_eval/.
#
#   bash tools/experiments/pred_eval.sh [PREDICTOR] [KINDS]     defaults: deploy/models/predictor_d1.safetensors "d1"
#
# Each run also goes with the paper's D1 deltas (0.93 / 0.95) in place of the checkpoint's, as the row
# frontier+pred-delta (a fixed value from the paper, not tuned here), and with the δs that
# `tune-predictor --planning` chose on the tuning maps (seed 100) for >= 99% map accuracy (docs/RESULTS.md,
# "δs tuned for planning", re-tuned for the retrained checkpoint: 0.8 / 0.9 at 98%, 0.9 / 0.85 at 85%;
# override with TUNED_98 / TUNED_85="DF DO").
# Runs under nice, 2 threads.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin/surveyor
predictor=${1:-deploy/models/predictor_d1.safetensors}
kinds=${2:-d1}
out=out/pred_eval
mkdir -p "$out"
run() {  # kind, target, name, then planner flags
  local kind=$1 target=$2 name=$3
  shift 3
  nice -n 15 $bin eval --maps "$out/${kind}_eval.mapset" --target "$target" --threads 2 \
    --json "$out/${kind}_${target}_${name}.json" "$@" | tee "$out/${kind}_${target}_${name}.txt"
}
for kind in $kinds; do
  [[ -f $out/${kind}_eval.mapset ]] || $bin maps generate --kind "$kind" --count 100 --seed 1000 --out "$out/${kind}_eval.mapset"
  # The checkpoint's deltas first (the result), then the paper's deltas (a sensitivity check).
  for target in 0.98 0.85; do
    run "$kind" $target frontier --planner frontier
    run "$kind" $target pred --planner frontier+pred --predictor "$predictor"
    $bin eval --compare "$out/${kind}_${target}_frontier.json" "$out/${kind}_${target}_pred.json" \
      | tee "$out/${kind}_${target}_compare.txt"
  done
  for target in 0.98 0.85; do
    run "$kind" $target pred_paper_deltas --planner frontier+pred --predictor "$predictor" --delta-free 0.93 --delta-obstacle 0.95
    $bin eval --compare "$out/${kind}_${target}_frontier.json" "$out/${kind}_${target}_pred.json" \
      "$out/${kind}_${target}_pred_paper_deltas.json" | tee "$out/${kind}_${target}_compare.txt"
  done
  for target in 0.98 0.85; do
    if [[ $target == 0.98 ]]; then read -r df dob <<<"${TUNED_98:-0.8 0.9}"; else read -r df dob <<<"${TUNED_85:-0.9 0.85}"; fi
    run "$kind" $target pred_tuned --planner frontier+pred --predictor "$predictor" --delta-free "$df" --delta-obstacle "$dob"
    $bin eval --compare "$out/${kind}_${target}_frontier.json" "$out/${kind}_${target}_pred_tuned.json" \
      | tee "$out/${kind}_${target}_compare_tuned.txt"
  done
done
