#!/usr/bin/env bash
# The predictor service benchmark grid (docs/BENCHMARKS.md, "Predictor service"): for batching off
# (--max-batch 1) and on (--max-batch 16, --max-wait-ms 2), a fresh surveyor-predictor on CHECKPOINT and
# surveyor-predictor-bench with 1, 4 and 16 concurrent clients on a d1-sized (62 x 64) map. One JSON line per
# cell, prefixed with the service's batching settings.
#   predictor_service/bench.sh [CHECKPOINT] [REQUESTS_PER_CLIENT]
set -euo pipefail
cd "$(dirname "$0")/.."
checkpoint=${1:-deploy/models/predictor_d1.safetensors}
requests=${2:-200}
bin=${BIN_DIR:-build/bin}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds/loopback.xml}
run="predbench-$$"
for batching in "1 0" "16 2"; do
  read -r max_batch max_wait <<<"$batching"
  "$bin/surveyor-predictor" --checkpoint "$checkpoint" --run "$run" --max-batch "$max_batch" \
    --max-wait-ms "$max_wait" --stats-seconds 0 >"/tmp/$run-service.log" 2>&1 &
  service=$!
  for clients in 1 4 16; do
    n=$requests
    ((clients > 1)) && n=$((requests / 2))
    echo -n "{\"max_batch\": $max_batch, \"max_wait_ms\": $max_wait, \"result\": "
    "$bin/surveyor-predictor-bench" --run "$run" --clients "$clients" --requests "$n" --warmup 10 \
      --timeout-ms 20000 | tr -d '\n'
    echo "}"
  done
  kill -TERM "$service"
  wait "$service"
  tail -1 "/tmp/$run-service.log" >&2
done
