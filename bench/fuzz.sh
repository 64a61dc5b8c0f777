#!/usr/bin/env bash
# bench/fuzz.sh SECONDS [TARGET...]: builds the libFuzzer targets (clang, ASan + UBSan, build folder
# ${FUZZ_BUILD_DIR:-build-fuzz}) and runs each for SECONDS, one after the other, then prints one line per
# target: executions, coverage (libFuzzer's final cov: edges and ft: features), corpus size, crashes.
# Seeds: tests/data/fuzz/<target>/ (committed); the growing corpus stays in <build>/corpus/<target>/,
# crash inputs land in <build>/artifacts/<target>/. See docs/QUALITY.md for what each target checks.
#   FUZZ_JOBS   build parallelism (default 2)      FUZZ_NICE  nice level of the fuzz runs (default 19)
#   FUZZ_TIMEOUT  seconds one input may take before it counts as a hang (default 10; libFuzzer measures wall
#                 time, so on a loaded machine raise it: docs/QUALITY.md has a 1 s input taking 48 s at nice 15)
#   FUZZ_FLAGS  extra libFuzzer flags. Not -jobs/-workers: libFuzzer then writes each job's output to
#               ./fuzz-N.log instead of the log this script reads (one process is already one worker)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:?usage: bench/fuzz.sh SECONDS [TARGET...]}
shift
all_targets=(map_set ros_map image_import houseexpo config wire safetensors)
targets=("${@:-${all_targets[@]}}")
build=${FUZZ_BUILD_DIR:-build-fuzz}
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"

mkdir -p "$build"
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSURVEYOR_FUZZ=ON \
  -DSURVEYOR_BUILD_TESTS=OFF -DSURVEYOR_BUILD_BENCH=OFF -DSURVEYOR_NATIVE=OFF >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
nice -n "${FUZZ_NICE:-19}" cmake --build "$build" -j "${FUZZ_JOBS:-2}" \
  --target $(printf 'surveyor_fuzz_%s ' "${targets[@]}")

# Extra seeds that are not ours to commit: a few real DungeonMaps pictures, when the shared data is here.
dungeon=../shared/data/dungeon_maps/train
extra_seeds() { [[ $1 == image_import && -d $dungeon ]] && printf "%s\n" "$dungeon"/{1,100,200}.png || true; }

results=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" artifacts="$build/artifacts/$t" log="$build/fuzz-$t.log"
  mkdir -p "$corpus" "$artifacts"
  cp -n tests/data/fuzz/"$t"/seeds/* "$corpus"/ 2>/dev/null || true
  while read -r f; do [[ -f $f ]] && cp -n "$f" "$corpus"/ || true; done < <(extra_seeds "$t")
  marker="$build/.fuzz-start-$t"
  touch "$marker"
  start=$(date +%s)
  echo "== $t: ${seconds}s (log $log)"
  # -timeout: a single input taking over FUZZ_TIMEOUT s counts as a finding (a hang); -rss_limit_mb: so does 2 GB.
  set +e
  nice -n "${FUZZ_NICE:-19}" "$build/bin/surveyor_fuzz_$t" -max_total_time="$seconds" -print_final_stats=1 \
    -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$artifacts/" ${FUZZ_FLAGS:-} "$corpus" \
    >"$log" 2>&1
  rc=$?
  set -e
  took=$(($(date +%s) - start))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' "$log" | tail -1 || true)
  # Findings: crash-, leak-, timeout-, oom- files. slow-unit- files (an input over -report_slow_units, 10 s of
  # wall time) are listed but are not findings: FUZZ_TIMEOUT decides what counts as a hang.
  crashes=$(find "$artifacts" -type f -newer "$marker" ! -name 'slow-unit-*' | wc -l)
  line=$(printf '%-13s execs %10s  %-32s crashes %d  %4ds  exit %d' "$t" "${execs:-0}" "${cov:-cov: ?}" \
    "$crashes" "$took" "$rc")
  echo "$line"
  find "$artifacts" -type f -newer "$marker" | sed 's/^/   new artifact: /'
  results+=("$line")
done
echo
echo "fuzz summary (${seconds}s per target, clang $(clang++ -dumpversion), $(nproc) cores):"
printf '%s\n' "${results[@]}"
