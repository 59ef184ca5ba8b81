#!/usr/bin/env bash
# A plan on a real single scan, as docs/perception.md shows it: the 128-beam campus road, cropped
# to 20 m around the sensor, from the road's west end to its middle (10.5 m). The path is found,
# re-checked densely, and it stays on level ground (minimum Isg above 0.9).
set -euo pipefail
bin=$1
scan=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
printf 'crop:\n  min_m: [-20, -20, -5]\n  max_m: [20, 20, 5]\n' > "$dir/crop_20m.yaml"
out=$("$bin" plan --cloud "$scan" --up auto --config "$dir/crop_20m.yaml" --start -17.5,-4,0 --goal -8,0,0 \
      --time 5 --png "$dir/plan.png" -o "$dir/plan" 2>/dev/null)
echo "$out"
grep -q "^result: found" <<< "$out" || { echo "FAIL no path"; exit 1; }
length=$(sed -n 's/^length \([0-9.]*\) m.*/\1/p' <<< "$out")
min_isg=$(sed -n 's/^minimum Isg \([0-9.]*\) .*/\1/p' <<< "$out")
# At least the straight line between the poses (10.3 m), at most a third longer.
awk -v l="$length" -v m="$min_isg" 'BEGIN { exit !(l >= 10.3 && l <= 13.7 && m > 0.9) }' ||
  { echo "FAIL length $length m, minimum Isg $min_isg"; exit 1; }
[ -s "$dir/plan.png" ] || { echo "FAIL no picture"; exit 1; }
echo "real-scan plan OK: $length m, minimum Isg $min_isg"
