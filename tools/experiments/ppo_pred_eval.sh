#!/usr/bin/env bash
# Reproduces the ppo+pred table of docs/RESULTS.md: a policy trained with prediction in the loop against the
# frontier planner and against frontier+pred with the same predictor and δs (the policy's untrained greedy
# self), on the 100 held-out maps (seed 1000) of its kind, greedy and sampled. Writes the JSON runs, their
# summaries and the compare table to out/ppo_pred_eval/.
#
#   bash tools/experiments/ppo_pred_eval.sh CHECKPOINT [KIND] [TARGET]     defaults: d1 0.98
#
# The predictor and δs are the ones the checkpoint was trained with (eval --planner ppo+pred reads them from
# it); frontier+pred is run with the same ones. Runs under nice, 2 threads.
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
read -r predictor df dob < <(python3 - "$ckpt" <<'PY'
import json, struct, sys
with open(sys.argv[1], "rb") as f:
    header = json.loads(f.read(struct.unpack("<Q", f.read(8))[0]))
c = json.loads(header["__metadata__"]["ppo.config"])
print(c.get("predictor") or "-", c.get("predictor_delta_free", -1), c.get("predictor_delta_obstacle", -1))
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
run frontier_pred --planner frontier+pred --predictor "$predictor" "${deltas[@]}"
run ppo_pred --planner ppo+pred --checkpoint "$ckpt"
run ppo_pred_sampled --planner ppo+pred --checkpoint "$ckpt" --sample
$bin eval --compare "$out/${kind}_${target}_frontier.json" "$out/${kind}_${target}_frontier_pred.json" \
  "$out/${kind}_${target}_ppo_pred.json" "$out/${kind}_${target}_ppo_pred_sampled.json" \
  | tee "$out/${kind}_${target}_compare.txt"
