#!/usr/bin/env bash
# tools/experiments/ppo_eval.sh CHECKPOINT NAME: the PPO rows of docs/RESULTS.md. Evaluates a policy checkpoint
# on the 100 held-out d1 maps (seed 1000) at 98% and 85%: greedy and sampled, each alone and with the frontier fallback,
# against the cost-utility frontier planner on the same maps; writes JSON runs and the compare tables to
# out/ppo_eval/NAME/. SURVEYOR_BIN picks another surveyor binary (default build/bin/surveyor); FALLBACK_AFTER the
# fallback trigger (default 1, tuned on the d1 tuning maps, seed 100: out/fallback_tune, docs/RESULTS.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
[[ $# -eq 2 ]] || { echo "usage: $0 CHECKPOINT NAME" >&2; exit 2; }
checkpoint=$1
out=out/ppo_eval/$2
bin=${SURVEYOR_BIN:-build/bin/surveyor}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds/loopback.xml}
mkdir -p "$out"
maps=out/baselines/d1_eval.mapset
[[ -f $maps ]] || $bin maps generate --kind d1 --count 100 --seed 1000 --out "$maps"
for target in 0.98 0.85; do
  frontier=out/baselines/d1_${target}_frontier.json  # as tools/experiments/frontier_baselines.sh writes it
  [[ -f $frontier ]] || $bin eval --maps "$maps" --planner frontier --target $target --json "$frontier"
  $bin eval --maps "$maps" --planner ppo --checkpoint "$checkpoint" --target $target --json "$out/ppo_$target.json"
  $bin eval --maps "$maps" --planner ppo --checkpoint "$checkpoint" --sample --target $target --json "$out/ppo_sampled_$target.json"
  $bin eval --maps "$maps" --planner ppo --checkpoint "$checkpoint" --fallback-after "${FALLBACK_AFTER:-1}" --target $target \
    --json "$out/ppo_greedy_fallback_$target.json"
  $bin eval --maps "$maps" --planner ppo --checkpoint "$checkpoint" --sample --fallback-after "${FALLBACK_AFTER:-1}" --target $target \
    --json "$out/ppo_fallback_$target.json"
  $bin eval --compare "$frontier" "$out/ppo_$target.json" "$out/ppo_sampled_$target.json" \
    "$out/ppo_greedy_fallback_$target.json" "$out/ppo_fallback_$target.json" | tee "$out/compare_$target.txt"
done
