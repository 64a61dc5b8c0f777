#!/usr/bin/env bash
# Reproduces the frontier+prior tables of docs/RESULTS.md: the cost-utility frontier planner on the observed
# map with the map predictor's obstacles stopping its gain rays (docs/PREDICTOR.md), against the frontier
# planner, at 98% and 85%.
#
#   bash tools/experiments/prior_eval.sh tune [KINDS]      the λ x δ_obstacle grid on the tuning maps
#   bash tools/experiments/prior_eval.sh heldout [KINDS]   the chosen pair on the 100 held-out maps, once
#
# KINDS defaults to "d1 d2"; each kind uses its shipped predictor (deploy/models/predictor_KIND.safetensors).
# tune: d1 on seeds 100 (100 maps) and 101 (300 maps), d2 on seed 100 (200 maps), the frontier planner's
# tuning maps; grids LAMBDAS and DELTAS (environment, defaults below), the frontier planner at each λ beside
# them. heldout: seed 1000, 100 maps (as tools/experiments/frontier_baselines.sh): the frontier planner with
# its defaults, the frontier planner at the λ the same grid chose for it (FRONTIER_LAMBDA below) and
# frontier+prior with the pair chosen on the tuning maps (CHOSEN below), then `eval --compare` of the three.
# The rule for both: the fewest mean steps over all tuning maps of the kind among settings with >= 99% success.
# Writes JSON runs, summaries and compare tables to out/prior_eval/. Runs under nice, 2 threads.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin/surveyor
mode=${1:-}
kinds=${2:-d1 d2}
out=out/prior_eval
[[ $mode == tune || $mode == heldout ]] || { echo "usage: prior_eval.sh tune|heldout [KINDS] (got mode '$mode')" >&2; exit 1; }
for kind in $kinds; do
  [[ $kind == d1 || $kind == d2 ]] || { echo "prior_eval.sh: unknown kind '$kind' (d1 or d2)" >&2; exit 1; }
done
mkdir -p "$out"
LAMBDAS=${LAMBDAS:-0.1 0.15 0.2 0.3}
DELTAS=${DELTAS:-0 0.3 0.5 0.7}
# "lambda delta_obstacle" per kind and target, chosen by prior_eval.sh tune (docs/RESULTS.md, "frontier+prior").
declare -A CHOSEN=([d1_0.98]="0.15 0.3" [d1_0.85]="0.1 0.5" [d2_0.98]="0.15 0" [d2_0.85]="0.1 0.3")
declare -A FRONTIER_LAMBDA=([d1_0.98]=0.3 [d1_0.85]=0.1 [d2_0.98]=0.1 [d2_0.85]=0.1)

maps_of() {  # kind, split -> map files (generated once)
  local kind=$1 split=$2 seeds file
  if [[ $split == heldout ]]; then seeds="1000:100"
  elif [[ $kind == d1 ]]; then seeds="100:100 101:300"
  else seeds="100:200"; fi
  for s in $seeds; do
    file=$out/${kind}_seed${s%%:*}.mapset
    [[ -f $file ]] || $bin maps generate --kind "$kind" --count "${s##*:}" --seed "${s%%:*}" --out "$file" >&2
    echo "$file"
  done
}
run() {  # maps, target, name, then planner flags: prints the summary line
  local maps=$1 target=$2 name=$3
  shift 3
  nice -n 15 $bin eval --maps "$maps" --target "$target" --threads 2 --json "$out/$name.json" "$@" \
    >"$out/$name.txt" 2>&1 || { cat "$out/$name.txt" >&2; exit 1; }
  grep -E '^frontier' "$out/$name.txt"
}

case $mode in
  tune)
    for kind in $kinds; do
      predictor=deploy/models/predictor_$kind.safetensors
      for maps in $(maps_of "$kind" tune); do
        set_name=$(basename "$maps" .mapset)
        for target in 0.98 0.85; do
          for lambda in $LAMBDAS; do
            echo "# $set_name target $target lambda $lambda"
            run "$maps" $target "${set_name}_${target}_l${lambda}_frontier" --planner frontier --lambda "$lambda"
            for delta in $DELTAS; do
              run "$maps" $target "${set_name}_${target}_l${lambda}_prior_d${delta}" --planner frontier+prior \
                --predictor "$predictor" --lambda "$lambda" --delta-obstacle "$delta"
            done
          done
        done
      done
    done
    ;;
  heldout)
    for kind in $kinds; do
      predictor=deploy/models/predictor_$kind.safetensors
      maps=$(maps_of "$kind" heldout)
      for target in 0.98 0.85; do
        read -r lambda delta <<<"${CHOSEN[${kind}_${target}]}"
        run "$maps" $target "${kind}_${target}_frontier" --planner frontier
        run "$maps" $target "${kind}_${target}_frontier_retuned" --planner frontier \
          --lambda "${FRONTIER_LAMBDA[${kind}_${target}]}"
        run "$maps" $target "${kind}_${target}_prior" --planner frontier+prior --predictor "$predictor" \
          --lambda "$lambda" --delta-obstacle "$delta"
        $bin eval --compare "$out/${kind}_${target}_frontier.json" "$out/${kind}_${target}_frontier_retuned.json" \
          "$out/${kind}_${target}_prior.json" | tee "$out/${kind}_${target}_compare.txt"
        $bin eval --compare "$out/${kind}_${target}_frontier_retuned.json" "$out/${kind}_${target}_prior.json" \
          | tee "$out/${kind}_${target}_compare_retuned.txt"
      done
    done
    ;;
esac
