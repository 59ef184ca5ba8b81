#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer (clang, ASan + UBSan): builds the `fuzz` preset, then runs each
# target for RUNS executions (default 10^6) from its seed corpus (fuzz/corpus/NAME), and prints one
# line a target. New inputs go to the corpus build/fuzz/campaign/NAME, reproducers of any crash,
# leak, timeout or out-of-memory to
# build/fuzz/campaign/artifacts, the log to build/fuzz/campaign/NAME.log; a finding makes the script
# exit non-zero.
#   scripts/fuzz.sh [RUNS] [TARGET...]
# FUZZ_MAX_SECONDS=N stops each target after N seconds as well (the bag reader runs ~100 inputs/s).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(pcd ply text bag mcap sqlite3 cdr perception_yaml segment terrain_json friction_labels octomap_bt robot_yaml score_json contact_json)
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
status=0
printf '%-16s %10s %8s %9s %8s  %s\n' target executions seconds exec/s peak_MB result
for t in "${targets[@]}"; do
  work=build/fuzz/campaign/$t  # the corpus: libFuzzer reads every file in it
  mkdir -p "$work" build/fuzz/campaign/artifacts
  log=build/fuzz/campaign/$t.log
  start=$(date +%s)
  if ASAN_OPTIONS=detect_leaks=1 ./build/fuzz/fuzz/fuzz_$t -runs="$runs" -max_total_time="${FUZZ_MAX_SECONDS:-0}" -seed=1 -timeout=10 -rss_limit_mb=2048 \
       -max_len=65536 -print_final_stats=1 -artifact_prefix="build/fuzz/campaign/artifacts/$t-" "$work" "fuzz/corpus/$t" >"$log" 2>&1; then
    result=ok
  else
    result="FINDING (see $log)"
    status=1
  fi
  secs=$(( $(date +%s) - start ))
  execs=$(grep -m1 'stat::number_of_executed_units' "$log" | awk '{print $2}')
  rate=$(grep -m1 'stat::average_exec_per_sec' "$log" | awk '{print $2}')
  rss=$(grep -m1 'stat::peak_rss_mb' "$log" | awk '{print $2}')
  printf '%-16s %10s %8s %9s %8s  %s\n' "$t" "${execs:--}" "$secs" "${rate:--}" "${rss:--}" "$result"
done
exit $status
