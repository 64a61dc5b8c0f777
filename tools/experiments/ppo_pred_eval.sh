#!/usr/bin/env bash
# Reproduces the ppo+pred and ppo+prior tables of docs/RESULTS.md: a policy trained with prediction in the loop
# against the frontier planner and against the planner it builds on with the same predictor and δs, on the 100
# held-out maps (seed 1000) of its kind, greedy and sampled. That planner is frontier+pred for a policy on the
# synthesised map (predictor_use map: the policy's untrained greedy self), and frontier+prior at each lambda of
# PRIOR_LAMBDAS (default: the checkpoint's planner_lambda) for a policy on the observed map (predictor_use
# prior). Writes the JSON runs, their summaries and the compare table to out/ppo_pred_eval/.
#
#   [PRIOR_LAMBDAS="0.3 0.15"] bash tools/experiments/ppo_pred_eval.sh CHECKPOINT [KIND] [TARGET]   defaults: d1 0.98
#
# The predictor and δs are the ones the checkpoint was trained with (eval --planner ppo+pred reads them from
# it); the planners are run with the same ones. Runs under nice, 2 threads.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin/surveyor
ckpt=${1:?usage: ppo_pred_eval.sh CHECKPOINT [KIND] [TARGET]}
kind=${2:-d1}
target=${3:-0.98}
out=out/ppo_pred_eval
mkdir -p "$out"
[[ -f $out/${kind}_eval.mapset ]] || $bin maps generate --kind "$kind" --count 100 --seed 1000 --out "$out/${kind}_eval.mapset"
# The training config stored in the checkpoint names the predictor and the δs (-1: the predictor's own).
# (a safetensors file: an 8-byte little-endian header length, then the JSON header with the metadata)
read -r predictor df dob use planner_lambda < <(python3 - "$ckpt" <<'PY'
import json, struct, sys
with open(sys.argv[1], "rb") as f:
    header = json.loads(f.read(struct.unpack("<Q", f.read(8))[0]))
c = json.loads(header["__metadata__"]["ppo.config"])
print(c.get("predictor") or "-", c.get("predictor_delta_free", -1), c.get("predictor_delta_obstacle", -1),
      c.get("predictor_use", "map"), c.get("planner_lambda", 0.3))
PY
)
[[ $predictor != - ]] || { echo "ppo_pred_eval.sh: $ckpt was trained without a predictor" >&2; exit 1; }
deltas=()
[[ $df == -1* ]] || deltas+=(--delta-free "$df")
[[ $dob == -1* ]] || deltas+=(--delta-obstacle "$dob")
run() {  # name, then planner flags
  local name=$1
  shift
  local json="$out/${kind}_${target}_${name}.json"
  nice -n ${NICE:-15} $bin eval --maps "$out/${kind}_eval.mapset" --target "$target" --threads 2 --json "$json" "$@" \
    | tee "$out/${kind}_${target}_${name}.txt"
}
[[ -f $out/${kind}_${target}_frontier.json ]] || run frontier --planner frontier
runs=("$out/${kind}_${target}_frontier.json")
if [[ $use == prior ]]; then
  for lambda in ${PRIOR_LAMBDAS:-$planner_lambda}; do
    run frontier_prior_l$lambda --planner frontier+prior --predictor "$predictor" "${deltas[@]}" --lambda "$lambda"
    runs+=("$out/${kind}_${target}_frontier_prior_l$lambda.json")
  done
else
  run frontier_pred --planner frontier+pred --predictor "$predictor" "${deltas[@]}"
  runs+=("$out/${kind}_${target}_frontier_pred.json")
fi
run ppo_pred --planner ppo+pred --checkpoint "$ckpt"
run ppo_pred_sampled --planner ppo+pred --checkpoint "$ckpt" --sample
$bin eval --compare "${runs[@]}" "$out/${kind}_${target}_ppo_pred.json" "$out/${kind}_${target}_ppo_pred_sampled.json" \
  | tee "$out/${kind}_${target}_compare.txt"
