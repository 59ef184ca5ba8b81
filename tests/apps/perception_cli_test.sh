#!/usr/bin/env bash
# Command-line tests of `slipnav segment` and `slipnav generate`: the default run on the embedded
# scene, the generator reproducing the shipped scenes bit for bit, and one test per kind of bad
# input (a message naming the file, a non-zero exit, no crash or hang).
# Usage: perception_cli_test.sh <slipnav binary> <maps/data/scenes dir>
set -u
bin=$(realpath "$1"); scenes=$(realpath "$2")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
fail=0
check() {  # name, expected rc, regex on stdout+stderr, command...
  local name=$1 want=$2 re=$3; shift 3
  timeout 120 "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" -ne "$want" ]; then echo "FAIL $name: exit $rc, expected $want"; tail -5 "$tmp/err"; fail=1; return; fi
  if ! cat "$tmp/out" "$tmp/err" | grep -Eq -- "$re"; then
    echo "FAIL $name: output does not match /$re/"; head -c 2000 "$tmp/out"; tail -5 "$tmp/err"; fail=1; return
  fi
  if grep -Ewq "nan|-nan|inf" "$tmp/out"; then echo "FAIL $name: NaN or inf in the output"; fail=1; return; fi
  echo "ok   $name"
}

# The default: the embedded two-ramp scene → map, PLY, OctoMap, tables.
check "segment runs on the embedded scene" 0 "wrote slipnav_terrain.json, slipnav_terrain.ply, slipnav_terrain.bt" "$bin" segment
check "segment finds the steep ramp" 0 "ground +[0-9.]+ +25\.9[0-9]" "$bin" segment
check "segment prints the edges" 0 "convex|concave" "$bin" segment
check "segment shows progress on stderr" 0 "\[ *[0-9]+%\] region growing" "$bin" segment
for f in slipnav_terrain.json slipnav_terrain.ply slipnav_terrain.bt; do
  [ -s "$f" ] || { echo "FAIL segment wrote no $f"; fail=1; }
done
grep -q '"format": *"slipnav-terrain/1"' slipnav_terrain.json || { echo "FAIL terrain map format"; fail=1; }
check "segment writes a picture" 0 "wrote seg\.png" "$bin" segment --png seg.png -o seg.json
head -c 8 seg.png | od -An -c | grep -q 'P   N   G' || { echo "FAIL seg.png is not a PNG"; fail=1; }
check "segment on one thread" 0 "wrote t1\.json" "$bin" segment --threads 1 -o t1.json
check "segment on three threads" 0 "wrote t3\.json" "$bin" segment --threads 3 -o t3.json
if cmp -s t1.json t3.json && cmp -s t1.ply t3.ply; then echo "ok   one and three threads write the same files"
else echo "FAIL one and three threads wrote different terrain maps"; fail=1; fi
check "segment: a negative thread count" 1 "--threads" "$bin" segment --threads -1
check "print the default configuration" 0 "grow_max_curvature" "$bin" segment --print-config
"$bin" segment --print-config > p.yaml
check "a configuration file" 0 "wrote" "$bin" segment --config p.yaml -o cfg.json
# The extent of the embedded scene's ground truth (maps/data/scenes/two-ramp.truth.json): x −3 … 6.56 m,
# y −3 … 3 m; the segmented map's boundary lies on the voxels, within a voxel of it.
check "segment prints the map's extent" 0 "map extent \(levelled frame\): x -3\.0[0-9] \.\. 6\.[56][0-9] m, y -3\.0[0-9] \.\. 3\.0[0-9] m" "$bin" segment -o ext.json
check "a gravity option" 0 "up axis used \(cloud frame\): 0\.0000 0\.0000 1\.0000" "$bin" segment --up 0,0,1 -o up.json

# Costmaps for navigation stacks, from the embedded scene and from a terrain map.
check "costmap on the embedded scene" 0 "wrote cm/worst" "$bin" costmap --resolution 0.2 --headings 4 -o cm
for f in cm/worst.pgm cm/worst.yaml cm/heading_03.pgm cm/heading_03.yaml cm/layers.f32 cm/layers.json; do
  [ -s "$f" ] || { echo "FAIL costmap wrote no $f"; fail=1; }
done
grep -q '^mode: scale' cm/worst.yaml || { echo "FAIL costmap YAML mode"; fail=1; }
check "costmap from a terrain map" 0 "lethal" "$bin" costmap --map slipnav_terrain.json --resolution 0.25 --headings 2 -o cm2
check "costmap: bad resolution" 1 "resolution must be > 0" "$bin" costmap --map slipnav_terrain.json --resolution 0
check "costmap: bad threshold" 1 "--threshold 2" "$bin" costmap --map slipnav_terrain.json --threshold 2
check "costmap with the contact-set margin" 0 "slip model: contact-set" "$bin" costmap --map slipnav_terrain.json --resolution 0.5 --headings 2 --model contact-set -o cm3
check "costmap: --contact-set is an alias" 0 "slip model: contact-set" "$bin" costmap --map slipnav_terrain.json --resolution 0.5 --headings 2 --contact-set -o cm4
if cmp -s cm3/layers.f32 cm4/layers.f32; then echo "ok   --contact-set and --model contact-set give the same costmap"
else echo "FAIL --contact-set and --model contact-set differ"; fail=1; fi
check "costmap: --delta mechanics is an alias" 0 "slip model: mechanics" "$bin" costmap --map slipnav_terrain.json --resolution 0.5 --headings 2 --delta mechanics -o cm5
check "costmap: an unknown model" 1 "--model: rules not in" "$bin" costmap --map slipnav_terrain.json --model rules
check "costmap: a model and an alias" 1 "--model excludes --contact-set|--contact-set excludes --model" "$bin" costmap --map slipnav_terrain.json --model paper --contact-set
check "costmap: aliases that disagree" 1 "--contact-set and --delta mechanics: give one --model" "$bin" costmap --map slipnav_terrain.json --contact-set --delta mechanics
check "costmap: a tip-over threshold out of range" 1 "--tip-threshold" "$bin" costmap --map slipnav_terrain.json --tip-threshold 3

# The generator reproduces the shipped scenes bit for bit from their seed.
for s in two-ramp tab4-a step; do
  check "generate $s" 0 "$s: [0-9]+ points" "$bin" generate "$s" --seed 1 -o gen
  if cmp -s "gen/$s.pcd" "$scenes/$s.pcd" && cmp -s "gen/$s.truth.json" "$scenes/$s.truth.json"; then
    echo "ok   generated $s equals the shipped one, bit for bit"
  else
    echo "FAIL generated $s differs from $scenes/$s.pcd"; fail=1
  fi
done
check "a different seed gives different noise" 0 "points" "$bin" generate step --seed 2 -o gen2
cmp -s gen2/step.pcd "$scenes/step.pcd" && { echo "FAIL seed 2 gave the seed-1 file"; fail=1; }
check "list the scenes" 0 "fig9-oblique" "$bin" generate --list
check "unknown scene" 1 "unknown scene 'moon'.*known: tab4-a" "$bin" generate moon
# The benchmarks' terrain field, cut at the points asked for, and segmented into ground.
check "generate the terrain field" 0 "field: 60000 points" "$bin" generate --field-points 60000 -o gen3 --encoding binary
if grep -aq "^POINTS 60000" gen3/field.pcd; then echo "ok   the field's PCD holds 60000 points"; else echo "FAIL field.pcd: not 60000 points"; fail=1; fi
check "segment the terrain field" 0 "ground" "$bin" segment gen3/field.pcd -o gen3/field_map.json
check "a field of no points" 1 "field-points" "$bin" generate --field-points 0

# Bad input, one per kind.
check "missing file" 1 "missing\.pcd: no such file" "$bin" segment missing.pcd
: > empty.pcd
check "empty file" 1 "empty\.pcd: the file is empty" "$bin" segment empty.pcd
printf 'VERSION .7\nFIELDS x y z\nSIZE 4 4\n' > malformed.pcd
check "malformed header" 1 "malformed\.pcd: malformed PCD header: no DATA line" "$bin" segment malformed.pcd
head -c 300000 "$scenes/step.pcd" > truncated.pcd
check "truncated file" 1 "truncated\.pcd: truncated PCD" "$bin" segment truncated.pcd
echo "LASF" > cloud.las
check "unknown format" 1 "cloud\.las: unknown cloud format '\.las'" "$bin" segment cloud.las
printf 'x y z\n0 0 0\nnan nan nan\n' > invalid.txt
check "all-invalid cloud" 1 "invalid\.txt: all 2 points are invalid" "$bin" segment invalid.txt
printf 'x y\n1 2\n' > noz.txt
check "missing z field" 1 "noz\.txt:1: the header names no x, y and z" "$bin" segment noz.txt
printf '1 2 3\n1e12 0 0\n' > absurd.txt
check "absurd coordinates" 1 "absurd\.txt:2: absurd coordinate" "$bin" segment absurd.txt
printf '1 2 3\n4 5 6\n7 8 9\n' > tiny.txt
check "too few points for a surface" 1 "no planar surface found" "$bin" segment tiny.txt
printf '#ROSBAG V2.0\nnot really a bag' > junk.bag
check "corrupt bag without topic option" 1 "junk\.bag: corrupt ROS bag" "$bin" segment junk.bag
check "corrupt bag" 1 "junk\.bag: corrupt ROS bag: a record header runs past the end" "$bin" segment junk.bag --topic /points
check "a cloud above the point budget" 1 "two-ramp\.pcd: 152165 points: above the limit of 1000" "$bin" segment --max-points 1000
check "bad gravity" 1 "gravity 'sideways'" "$bin" segment --up sideways
printf 'voxel: {size_m: fast}\n' > bad.yaml
check "bad configuration value" 1 "bad\.yaml: voxel\.size_m: bad value" "$bin" segment --config bad.yaml
printf 'voxels: {size_m: 0.1}\n' > typo.yaml
check "unknown configuration section" 1 "typo\.yaml: unknown section 'voxels'" "$bin" segment --config typo.yaml
exit $fail
