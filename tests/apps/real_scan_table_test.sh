#!/usr/bin/env bash
# The surface table of `slipnav segment` on a real single scan: the ground bridged across ring
# gaps (no return of its own) is listed as "bridged" with 0 points, one row for each surface of
# the written map whose inlier_count is 0, and every other ground row has points.
set -euo pipefail
bin=$1
scan=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
out=$("$bin" segment "$scan" --up auto -o "$dir/map.json" 2>/dev/null)
bridged=$(awk '$2 == "bridged"' <<< "$out" | wc -l)
bridged_with_points=$(awk '$2 == "bridged" && $8 != 0' <<< "$out" | wc -l)
ground_without_points=$(awk '$2 == "ground" && $8 == 0' <<< "$out" | wc -l)
in_map=$(python3 -c "import json, sys; m = json.load(open(sys.argv[1])); print(sum(1 for s in m['surfaces'] if s.get('inlier_count', 0) == 0))" "$dir/map.json")
echo "bridged rows $bridged, surfaces without returns in the map $in_map"
[ "$bridged" -gt 0 ] || { echo "FAIL no bridged surface"; exit 1; }
[ "$bridged" -eq "$in_map" ] || { echo "FAIL $bridged bridged rows, $in_map surfaces without returns"; exit 1; }
[ "$bridged_with_points" -eq 0 ] && [ "$ground_without_points" -eq 0 ] || { echo "FAIL kinds and points disagree"; exit 1; }
echo "segment table OK"
