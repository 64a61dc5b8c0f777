#!/usr/bin/env bash
# Per-step cost of frontier+pred through the predictor service against the local copy of the network, on the
# first MAPS held-out d1 maps (seed 1000) at 98% with the paper's D1 deltas (docs/BENCHMARKS.md, "frontier+pred
# through the service"). Starts its own surveyor-predictor in a private run, evaluates local (1 thread),
# service (1 thread) and service (2 threads: one client per thread), then local (2 threads), and checks that
# the service runs walked the same paths as the local one. Writes out/pred_service_cost/*.{json,txt}.
#
#   [DELTAS='--delta-free X --delta-obstacle Y'] bash tools/experiments/pred_service_cost.sh [MAPS] [PREDICTOR]
#   defaults: the paper's D1 deltas (0.93 / 0.95), 10 maps, deploy/models/predictor_d1.safetensors
set -euo pipefail
cd "$(dirname "$0")/../.."
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds/loopback.xml}
bin=build/bin
n=${1:-10}
predictor=${2:-deploy/models/predictor_d1.safetensors}
out=out/pred_service_cost
run=predcost-$$
mkdir -p "$out"
set_file=out/baselines/d1_eval.mapset
[[ -f $set_file ]] || { mkdir -p out/baselines; $bin/surveyor maps generate --kind d1 --count 100 --seed 1000 --out "$set_file"; }
nice -n 15 $bin/surveyor-predictor --checkpoint "$predictor" --run "$run" --stats-seconds 0 >"$out/service.log" 2>&1 &
service=$!
trap 'kill $service 2>/dev/null; wait $service 2>/dev/null || true' EXIT
deltas=${DELTAS:-"--delta-free 0.93 --delta-obstacle 0.95"}
ev() {  # name, threads, then planner flags
  local name=$1 threads=$2
  shift 2
  local t0
  t0=$(date +%s.%N)
  nice -n 15 $bin/surveyor eval --maps "$set_file" --limit "$n" --target 0.98 --threads "$threads" \
    --planner frontier+pred $deltas --json "$out/$name.json" "$@" 2>&1 | grep -v '^\[' | tee "$out/$name.txt"
  echo "$name wall $(echo "$(date +%s.%N) - $t0" | bc) s" | tee -a "$out/$name.txt"
}
ev local_t1 1 --predictor "$predictor"
ev service_t1 1 --predictor-service --run "$run"
ev service_t2 2 --predictor-service --run "$run"
ev local_t2 2 --predictor "$predictor"
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
runs = {k: json.load(open(f"{out}/{k}.json")) for k in ("local_t1", "service_t1", "service_t2", "local_t2")}
ref = runs["local_t1"]["episodes"]
for k, r in runs.items():
    same = sum(a["path"] == b["path"] and a["map"] == b["map"] for a, b in zip(ref, r["episodes"]))
    s = r["summary"]
    print(f"{k:11s} episodes equal to local_t1's: {same}/{len(ref)}  steps {s['mean_steps']:.1f}  "
          f"decision {s['mean_decision_ms']:.2f} ms/step  predictor {s['mean_prediction_ms']:.2f} ms/run  "
          f"fallback steps {r.get('predictor_service', {}).get('fallback_steps', '-')}")
PY
