#!/usr/bin/env bash
# The main job on a fresh machine: install, build, then a short distributed training run on loopback DDS
# (surveyor launch: a learner + 2 actors, imitation warm start + PPO, deploy/configs/quickstart.yaml) and its
# evaluation on held-out maps against the frontier planners: the paper-style table, path figures and the
# learning curve, all under out/quickstart/. After the build: 1.5 minutes on an idle 2-core host.
set -euo pipefail
cd "$(dirname "$0")/.."
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"
bash tools/install_deps.sh
bash tools/build.sh
out=out/quickstart
rm -rf "$out"
mkdir -p "$out"
bin=build/bin/surveyor
target=0.85
# Training (seed 1) and held-out evaluation (seed 1000) maps never overlap.
$bin maps generate --kind d1 --count 200 --seed 1 --out "$out/d1_train.mapset"
$bin maps generate --kind d1 --count 20 --seed 1000 --out "$out/d1_eval.mapset"
$bin maps stats "$out/d1_eval.mapset"
$bin launch --actors 2 --run quickstart --run-dir "$out/run" --maps "$out/d1_train.mapset" \
  --config deploy/configs/quickstart.yaml
policy=$(ls "$out"/run/checkpoints/update_*.safetensors | sort | tail -1)
echo "trained policy: $policy"
eval_one() {  # NAME PLANNER-ARGS...
  local name=$1
  shift
  $bin eval --maps "$out/d1_eval.mapset" --target "$target" --json "$out/$name.json" --paths "$out/paths_$name" "$@"
}
eval_one frontier --planner frontier
eval_one nearest --planner nearest
eval_one imitation --planner ppo --checkpoint "$out/run/checkpoints/imitation.safetensors" --sample
eval_one ppo --planner ppo --checkpoint "$policy" --sample
eval_one ppo_fallback --planner ppo --checkpoint "$policy" --sample --fallback-after 1
# For reference, what longer training reached: the work-in-progress policy shipped in deploy/models/wip
# (11.7M env steps, trained for 98%; docs/RESULTS.md), on the same maps.
eval_one wip_policy --planner ppo --checkpoint deploy/models/wip/ppo_d1_98_global.safetensors --sample
# The table's reductions are over the maps every compared run completes: the policy alone (a few minutes of
# training) completes too few, so it is compared with the frontier fallback; its own success rate and steps are
# in its eval summary line above.
$bin eval --compare "$out/frontier.json" "$out/nearest.json" "$out/ppo_fallback.json"
$bin plot-curve --metrics "$out/run/metrics.jsonl" --label "quickstart (launch, 2 actors)" --smooth 4 \
  --out "$out/learning_curve.png"
echo "path figures: $out/paths_*/; learning curve: $out/learning_curve.png; logs: $out/run/logs/"
