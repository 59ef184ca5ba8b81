#!/usr/bin/env bash
# Prints one SHA-256 line for every output of the shipped jobs: the default job, score, the terrain
# maps (JSON, PLY, .bt) segmented from the shipped scenes, their costmaps under each model, seeded
# plans and a generated scene. Timing lines are dropped first. Two builds whose digests are equal
# produce the same maps, costmaps and plans, byte for byte:
#   scripts/output-digests.sh build/release/slipnav > before.txt   # on one build
#   scripts/output-digests.sh build/release/slipnav | diff before.txt -   # on another
set -euo pipefail
bin=$(realpath "${1:-build/release/slipnav}")
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cd "$work"
untimed() { grep -Eiv 'time|[0-9.]+ ?(ms|s)\b|seconds' || true; }
digest() { printf '%s  %s\n' "$(sha256sum <"$2" | cut -c1-64)" "$1"; }

"$bin" | untimed >demo.txt; digest demo demo.txt
"$bin" score "$root/tests/data/spec_example1.json" >score.txt; digest score score.txt
for scene in two-ramp step tab4-a; do
  "$bin" segment "$root/maps/data/scenes/$scene.pcd" -o "$scene.json" | untimed >"$scene.segment.txt"
  for f in "$scene.json" "$scene.ply" "$scene.bt" "$scene.segment.txt"; do digest "$f" "$f"; done
  for model in rules mechanics contact-set; do
    opt=(--delta "$model"); [ "$model" = contact-set ] && opt=(--contact-set)
    "$bin" costmap --map "$scene.json" --resolution 0.1 --headings 8 "${opt[@]}" -o "cm-$scene-$model" | untimed \
      >"cm-$scene-$model.txt"
    for f in "cm-$scene-$model"/* "cm-$scene-$model.txt"; do digest "$f" "$f"; done
  done
done
# The path's shortcutting has a time budget (a quarter of --time): the contact-set model, a few
# hundred times slower per state, gets a budget long enough to converge, so that its path does not
# depend on how fast the machine is at the moment.
for model in rules mechanics contact-set; do
  opt=(--delta "$model"); [ "$model" = contact-set ] && opt=(--contact-set --time 20)
  "$bin" plan --seed 7 "${opt[@]}" -o "plan-$model" | untimed >"plan-$model.txt" || true
  grep -v '"planning_time_s"' "plan-$model.json" >"plan-$model.untimed.json" || true
  for f in "plan-$model.untimed.json" "plan-$model.csv" "plan-$model.txt"; do digest "$f" "$f"; done
done
"$bin" plan --map two-ramp.json --octomap two-ramp.bt --start=-2,-1.5,0 --goal 5.06,-1.5,0 --seed 3 -o plan-cloud | untimed >plan-cloud.txt || true
grep -v '"planning_time_s"' plan-cloud.json >plan-cloud.untimed.json || true
for f in plan-cloud.untimed.json plan-cloud.csv plan-cloud.txt; do digest "$f" "$f"; done
"$bin" generate step --seed 5 -o gen >/dev/null
for f in gen/*; do digest "$f" "$f"; done
