#!/usr/bin/env bash
# Reproduces the frontier+pred tables of docs/RESULTS.md: the cost-utility frontier planner on the map
# predictor's synthesised map against the frontier planner, on the 100 held-out maps (seed 1000) at 98% and
# 85%, with the exposure counting confidently predicted cells (docs/PREDICTOR.md). Writes JSON runs, the
# summaries and the compare tables to out/pred_eval/.
#
#   bash tools/experiments/pred_eval.sh [PREDICTOR] [KINDS]     defaults: deploy/models/predictor_d1.safetensors "d1"
#
# Each run also goes with the paper's deltas for that kind (D1: 0.93 / 0.95, D2: 0.9 / 0.99) in place of the
# checkpoint's, as the row frontier+pred-delta (fixed values from the paper, not tuned here), and with the δs that
# `tune-predictor --planning` chose on the tuning maps (seed 100) for >= 99% map accuracy (docs/RESULTS.md,
# "δs tuned for planning"; per kind: d1 (re-tuned for the retrained checkpoint) 0.8 / 0.9 at 98%, 0.9 / 0.85
# at 85%; d2 D2_TUNED_98 / D2_TUNED_85 below; override for every kind with TUNED_98 / TUNED_85="DF DO").
# Runs under nice, 2 threads.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin/surveyor
predictor=${1:-deploy/models/predictor_d1.safetensors}
kinds=${2:-d1}
out=out/pred_eval
mkdir -p "$out"
# The planning δs of each kind's shipped predictor (tune-predictor --planning on that kind's tuning maps).
D1_TUNED_98="0.8 0.9" D1_TUNED_85="0.9 0.85"
D2_TUNED_98="0.85 0.8" D2_TUNED_85="0.93 0.95"
tuned_deltas() {  # kind, target -> "DF DO"
  local kind=$1 target=$2 var
  if [[ $target == 0.98 ]]; then var=TUNED_98; else var=TUNED_85; fi
  if [[ -n ${!var:-} ]]; then echo "${!var}"; return; fi
  case $kind in
    d1) var=D1_$var ;;
    d2) var=D2_$var ;;
    *) echo "pred_eval.sh: no tuned deltas for kind '$kind' (set TUNED_98 / TUNED_85)" >&2; exit 1 ;;
  esac
  echo "${!var}"
}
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
    if [[ $kind == d2 ]]; then paper="0.9 0.99"; else paper="0.93 0.95"; fi
    read -r pf pob <<<"$paper"
    run "$kind" $target pred_paper_deltas --planner frontier+pred --predictor "$predictor" --delta-free "$pf" --delta-obstacle "$pob"
    $bin eval --compare "$out/${kind}_${target}_frontier.json" "$out/${kind}_${target}_pred.json" \
      "$out/${kind}_${target}_pred_paper_deltas.json" | tee "$out/${kind}_${target}_compare.txt"
  done
  for target in 0.98 0.85; do
    tuned=$(tuned_deltas "$kind" "$target")
    read -r df dob <<<"$tuned"
    run "$kind" $target pred_tuned --planner frontier+pred --predictor "$predictor" --delta-free "$df" --delta-obstacle "$dob"
    $bin eval --compare "$out/${kind}_${target}_frontier.json" "$out/${kind}_${target}_pred_tuned.json" \
      | tee "$out/${kind}_${target}_compare_tuned.txt"
  done
done
