#!/usr/bin/env bash
# tools/experiments/goal_label_clones.sh LABELS: the clone rows of docs/RESULTS.md ("Cloning the rollout-improved
# planner"). Fits four clones of a `surveyor goal-labels` file made on out/d1_train.mapset (behaviour cloning only,
# deploy/configs/ppo_d1_98_goals.yaml) and evaluates each greedy on the 100 d1 tuning maps (seed 100) at 98%
# against the frontier planner; runs in out/runs/clone{A,B,C,D}, the compare table on stdout. SURVEYOR_BIN picks
# another surveyor binary (default build/bin/surveyor).
set -euo pipefail
cd "$(dirname "$0")/../.."
[[ $# -eq 1 ]] || { echo "usage: $0 LABELS.jsonl" >&2; exit 2; }
labels=$1
bin=${SURVEYOR_BIN:-build/bin/surveyor}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds/loopback.xml}
maps=out/d1_tune.mapset
[[ -f $maps ]] || "$bin" maps generate --kind d1 --count 100 --seed 100 --out "$maps"
[[ -f out/runs/frontier_tune100.json ]] ||
  "$bin" eval --maps "$maps" --planner frontier --target 0.98 --json out/runs/frontier_tune100.json | tail -1
clone() {  # NAME, config overrides...
  local name=$1
  shift
  rm -rf "out/runs/$name"
  "$bin" train --local --maps out/d1_train.mapset --config deploy/configs/ppo_d1_98_goals.yaml --run-dir "out/runs/$name" \
    --stop-after-updates 0 --bc_labels="$labels" "$@" > "out/runs/$name.log" 2>&1
  grep "imitation: greedy" "out/runs/$name.log" | sed 's/.*info\] //'
  "$bin" eval --maps "$maps" --planner ppo --checkpoint "out/runs/$name/checkpoints/imitation.safetensors" \
    --target 0.98 --json "out/runs/$name/eval_tune.json" | tail -1
}
clone cloneA --bc_epochs=20 --bc_label_margin=1 --bc_label_temperature=2
clone cloneB --bc_epochs=20 --bc_label_margin=4 --bc_label_temperature=2
clone cloneC --bc_epochs=40 --bc_label_margin=1 --bc_label_temperature=2 --bc_label_symmetries=true
clone cloneD --bc_epochs=40 --bc_label_margin=4 --bc_label_temperature=4 --bc_label_symmetries=true
"$bin" eval --compare out/runs/frontier_tune100.json out/runs/clone{A,B,C,D}/eval_tune.json
