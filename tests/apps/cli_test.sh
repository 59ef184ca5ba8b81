#!/usr/bin/env bash
# Command-line tests of `slipnav`: the default job, `score` on files and streams, and one test per
# kind of bad input (message naming the field or file, non-zero exit, no crash).
# Usage: cli_test.sh <slipnav binary> <tests/data dir> <data/robots dir>
set -u
bin=$(realpath "$1"); data=$(realpath "$2"); robots=$(realpath "$3")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
check() {  # name, expected rc, regex on stdout+stderr, command...
  local name=$1 want=$2 re=$3; shift 3
  n=$((n + 1))
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" -ne "$want" ]; then echo "FAIL $name: exit $rc, expected $want"; cat "$tmp/err"; fail=1; return; fi
  if ! cat "$tmp/out" "$tmp/err" | grep -Eq -- "$re"; then
    echo "FAIL $name: output does not match /$re/"; head -c 2000 "$tmp/out"; cat "$tmp/err"; fail=1; return
  fi
  if grep -Ewq "nan|inf" "$tmp/out"; then echo "FAIL $name: NaN or inf in the output"; fail=1; return; fi
  echo "ok   $name"
}
score_text() { printf '%s' "$1" | "$bin" score -; }

good='{"s1":{"roll_deg":5,"mu_s":0.6},"s2":{"roll_deg":8,"mu_s":0.6},"robot_pose":{"roll_deg":6}}'

check "default job runs without arguments" 0 "Isg reaches 0 at roll 27\.56[0-9]* deg; atan\(mu_s\) = 27\.56" "$bin"
check "default job scores Tab. 4 A, B and C" 0 "C lateral trench" "$bin" demo
check "score a file" 0 '"status":"ok"' "$bin" score "$data/spec_example1.json"
check "score from stdin" 0 '"status":"ok".*"Isg":' score_text "$good"
check "pretty output" 0 '^  "status": "ok",' "$bin" score --pretty "$data/spec_example1.json"
check "help documents every field" 0 'options\.delta_override_deg' "$bin" score --help
check "help documents the result" 0 'N_s1_lim' "$bin" score --help
check "robot file gives the defaults" 0 '"status":"ok"' sh -c "printf '%s' '$good' | '$bin' score --robot '$robots/lazaro.yaml' -"

# Bad input: one per kind.
check "malformed JSON" 2 '"status":"invalid_input".*malformed JSON' score_text '{"s1": {"mu_s": 0.5,'
check "empty input" 2 'malformed JSON' score_text ''
check "binary garbage" 2 'malformed JSON' sh -c "head -c 300 /dev/urandom | '$bin' score -"
check "not an object" 2 'must be a JSON object' score_text '42'
check "unknown key" 2 'robot_pose\.rol_deg: unknown key' score_text '{"s1":{"mu_s":0.5},"s2":{"mu_s":0.5},"robot_pose":{"rol_deg":3}}'
check "unknown key allowed on request" 0 '"status":"ok"' sh -c "printf '%s' '{\"s1\":{\"mu_s\":0.5},\"s2\":{\"mu_s\":0.5},\"x\":1}' | '$bin' score --allow-unknown-keys -"
check "missing required key" 2 's1\.mu_s: missing' score_text '{"s1":{"roll_deg":3},"s2":{"mu_s":0.5}}'
check "missing surface" 2 's2: missing' score_text '{"s1":{"mu_s":0.5}}'
check "wrong type" 2 's1\.roll_deg = \\"10\\": must be a number' score_text '{"s1":{"roll_deg":"10","mu_s":0.5},"s2":{"mu_s":0.5}}'
check "wrong enumeration" 2 'case = \\"diagonal\\": must be one of' score_text '{"case":"diagonal","s1":{"mu_s":0.5},"s2":{"mu_s":0.5}}'
check "angle out of range" 2 'robot_pose\.pitch_deg = 90: \|angle\| must be < 90' score_text '{"s1":{"mu_s":0.5},"s2":{"mu_s":0.5},"robot_pose":{"pitch_deg":90}}'
check "mu_s not positive" 2 's2\.mu_s = 0: must be > 0' score_text '{"s1":{"mu_s":0.5},"s2":{"mu_s":0}}'
check "weight not positive" 2 'robot\.W = -255\.1: must be > 0' score_text '{"robot":{"W":-255.1},"s1":{"mu_s":0.5},"s2":{"mu_s":0.5}}'
check "overflowing number" 2 'number overflow' score_text '{"s1":{"mu_s":1e400},"s2":{"mu_s":0.5}}'

# Batch mode: a bad line gets an invalid_input result and the rest go on.
printf '%s\n%s\n\n%s\n' "$good" '{"s1":' "$good" >"$tmp/batch.jsonl"
"$bin" score --batch "$tmp/batch.jsonl" >"$tmp/bout" 2>"$tmp/berr"; rc=$?
n=$((n + 1))
if [ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/bout")" -eq 3 ] && sed -n 2p "$tmp/bout" | grep -q invalid_input &&
   sed -n 1p "$tmp/bout" | grep -q '"status":"ok"' && sed -n 3p "$tmp/bout" | grep -q '"status":"ok"' &&
   grep -q "batch.jsonl:2: invalid" "$tmp/berr"; then
  echo "ok   batch mode continues after a bad line"
else
  echo "FAIL batch mode (exit $rc)"; cat "$tmp/bout" "$tmp/berr"; fail=1
fi
for i in $(seq 1 200); do echo "$good"; done >"$tmp/good.jsonl"
check "batch of valid lines" 0 '"status":"ok"' "$bin" score --batch "$tmp/good.jsonl"

# Files.
check "missing input file" 1 '/nonexistent/config\.json: cannot open' "$bin" score /nonexistent/config.json
printf 'weight_N: -1\nwheels: {x_front_m: 0.2, x_rear_m: 0.2, track_m: 0.4}\ncog: {ka_m: 0, kd_m: 0.1}\n' >"$tmp/bad_robot.yaml"
check "bad robot file" 1 'bad_robot\.yaml: weight_N = -1.*must be > 0' sh -c "printf '%s' '$good' | '$bin' score --robot '$tmp/bad_robot.yaml' -"
check "unknown option" 1 'unknown|not expected|extras' "$bin" score --no-such-option

# Planning (the main job).
check "plan on the default scene" 0 'result: found' sh -c "cd '$tmp' && '$bin' plan --seed 3"
check "plan writes a picture" 0 'wrote .*plan\.png' sh -c "cd '$tmp' && '$bin' plan --seed 3 --png '$tmp/plan.png'"
check "plan: an unwritable picture" 1 'nonexistent/p\.png: cannot write the PNG' sh -c "cd '$tmp' && '$bin' plan --seed 3 --png /nonexistent/p.png"
check "plan with the arm lowered" 0 'result: found' sh -c "cd '$tmp' && '$bin' plan --seed 3 --arm 0,-0.2825"
check "plan: malformed arm" 1 "--arm 'up': expected theta1_deg,d2_m" "$bin" plan --arm up
check "plan writes the path" 0 'distance_m,x_m,y_m,yaw_deg' cat "$tmp/slipnav_plan.csv"
check "plan: start on the steep ramp" 4 'start invalid: isg_below_threshold \(Isg 0\.1[0-9]+ < 0\.200\)' sh -c "cd '$tmp' && '$bin' plan --start 2.8,-1.5,0"
check "plan: goal off the map" 5 'goal invalid: off_map' sh -c "cd '$tmp' && '$bin' plan --goal 40,0,0"
check "plan: malformed pose" 1 "--start '1,2': expected x,y,yaw_deg" "$bin" plan --start 1,2
check "plan: unknown planner" 1 "unknown planner 'Dijkstra'" sh -c "cd '$tmp' && '$bin' plan --planner Dijkstra"
check "plan: planner parameter" 0 'result: found' sh -c "cd '$tmp' && '$bin' plan --seed 2 --time 5 --param range=0.5"
check "plan: unknown planner parameter" 1 "RRTConnect has no parameter 'speed'" sh -c "cd '$tmp' && '$bin' plan --param speed=3"
check "plan: missing map" 1 '/nonexistent/map.json' "$bin" plan --map /nonexistent/map.json
"$bin" segment >/dev/null 2>&1 || true
# A level floor with a 0.5 m box standing on it, as a text cloud: the wheels on the floor and the
# chassis overlapping the box is a collision (with the wheels on the box top it is a lifted wheel).
awk 'BEGIN { for (x = -3; x <= 3; x += 0.025) for (y = -2; y <= 2; y += 0.025) printf "%.3f %.3f 0\n", x, y;
             for (x = 0.75; x <= 1.25; x += 0.02) for (y = -0.25; y <= 0.25; y += 0.02) for (z = 0.02; z <= 0.5; z += 0.02)
               if (x < 0.77 || x > 1.23 || y < -0.23 || y > 0.23 || z > 0.48) printf "%.3f %.3f %.3f\n", x, y, z }' > "$tmp/box.txt"
check "plan: start in collision" 4 'start invalid: collision' "$bin" plan --cloud "$tmp/box.txt" --start 0.5,0,0 --goal -2,0,0
check "plan: goal in collision" 5 'goal invalid: collision' "$bin" plan --cloud "$tmp/box.txt" --start -2,0,0 --goal 1.5,0,180
check "plan: around the box" 0 'result: found' "$bin" plan --cloud "$tmp/box.txt" --start -1,0,0 --goal 2.5,0,0 --seed 1 -o "$tmp/around"
check "plan: the box is ignored with --no-collision" 0 'body collision: off' "$bin" plan --cloud "$tmp/box.txt" --start -1,0,0 --goal 2.5,0,0 --no-collision -o "$tmp/through"
check "plan: missing cloud" 1 'x\.pcd' "$bin" plan --cloud x.pcd
printf '1 2 3\n' > "$tmp/one.txt"
check "plan: cloud without surfaces" 1 'one\.txt|no planar surface' "$bin" plan --cloud "$tmp/one.txt" --start 0,0,0 --goal 1,0,0
check "plan: cloud and map together" 1 'not both' "$bin" plan --cloud "$tmp/one.txt" --map "$tmp/one.txt"
printf '{"format": "slipnav-terrain/1", "surfaces": [{"normal": [0, 0, 1], "offset_m": 0, "mu_s": 0.5}]}' >"$tmp/bad_map.json"
check "plan: malformed map" 1 'bad_map\.json: surfaces\[0\]\.boundary_m: missing' "$bin" plan --map "$tmp/bad_map.json"

# slipnav margin: the general contact-set margin (docs/contact-margin.md).
margin_text() { printf '%s' "$1" | "$bin" margin -; }
plane='{"contacts": [{"point_m": [-0.187938524157, -0.2, 0.068404028665], "normal": [0.342020143326, 0, 0.939692620786], "mu_s": 0.6}, {"point_m": [-0.187938524157, 0.2, 0.068404028665], "normal": [0.342020143326, 0, 0.939692620786], "mu_s": 0.6}, {"point_m": [0.187938524157, -0.2, -0.068404028665], "normal": [0.342020143326, 0, 0.939692620786], "mu_s": 0.6}, {"point_m": [0.187938524157, 0.2, -0.068404028665], "normal": [0.342020143326, 0, 0.939692620786], "mu_s": 0.6}], "force_N": [0, 0, -100.0], "moment_Nm": [-0.0, 3.420201433257, 0.0]}'
# Four contacts on a 20° plane, the weight 0.1 m above their centre: margin 1 − tan 20°/0.6 = 0.393383.
check "margin: one plane is the closed form" 0 '"margin":0\.39338[0-9]*,.*"status":"ok"' margin_text "$plane"
check "margin: pretty output" 0 '^  "status": "ok"' sh -c "printf '%s' '$plane' | '$bin' margin --pretty -"
check "margin: help documents the input" 0 'point_m.*normal.*mu_s' "$bin" margin --help
check "margin: a moment one contact cannot hold" 0 '"status":"no_equilibrium"' margin_text '{"contacts":[{"point_m":[0,0,0],"normal":[0,0,1],"mu_s":0.5}],"force_N":[0,0,-100],"moment_Nm":[5,0,0]}'
check "margin: malformed JSON" 2 'malformed JSON' margin_text '{"contacts": ['
check "margin: overflowing number" 2 'malformed JSON.*overflow' margin_text '{"contacts":[{"point_m":[0,0,0],"normal":[0,0,1],"mu_s":1e999}],"force_N":[0,0,-1],"moment_Nm":[0,0,0]}'
check "margin: unknown key" 2 'contacts\[0\]: unknown key "mu"' margin_text '{"contacts":[{"point_m":[0,0,0],"normal":[0,0,1],"mu":0.5}],"force_N":[0,0,-1],"moment_Nm":[0,0,0]}'
check "margin: zero normal" 2 'contacts\[0\]\.normal: zero vector' margin_text '{"contacts":[{"point_m":[0,0,0],"normal":[0,0,0],"mu_s":0.5}],"force_N":[0,0,-1],"moment_Nm":[0,0,0]}'
check "margin: wrong vector length" 2 'force_N: expected \[x, y, z\]' margin_text '{"contacts":[{"point_m":[0,0,0],"normal":[0,0,1],"mu_s":0.5}],"force_N":[0,-1],"moment_Nm":[0,0,0]}'
check "margin: negative friction" 2 'contact 0: mu_s must be in \[0, 1000\]' margin_text '{"contacts":[{"point_m":[0,0,0],"normal":[0,0,1],"mu_s":-0.5}],"force_N":[0,0,-1],"moment_Nm":[0,0,0]}'
check "margin: no contacts" 2 'contacts: need 1 to 10' margin_text '{"contacts":[],"force_N":[0,0,-1],"moment_Nm":[0,0,0]}'
one_plane='{"s1":{"roll_deg":12,"mu_s":0.6},"s2":{"roll_deg":12,"mu_s":0.6},"robot_pose":{"roll_deg":12}}'
check "score --model contact-set: one plane is the closed form" 0 '"Isg":0\.64573906' sh -c "printf '%s' '$one_plane' | '$bin' score --model contact-set -"
check "score --model mechanics" 0 '"Isg":0\.64573906' sh -c "printf '%s' '$one_plane' | '$bin' score --model mechanics -"
check "score: an unknown model" 1 '--model' "$bin" score --model rules "$data/spec_example1.json"
check "margin: missing file" 1 '/nonexistent/c\.json: cannot open' "$bin" margin /nonexistent/c.json

# The light commands run without the commands module (nothing but the slip core is loaded); the
# others say where they looked for it.
nomod() { SLIPNAV_COMMANDS_MODULE=/nonexistent/slipnav_commands.so "$@"; }
check "light: default job without the commands module" 0 "Isg reaches 0 at roll 27\.56" nomod "$bin"
check "light: score without the commands module" 0 '"status":"ok".*"Isg":' nomod sh -c "printf '%s' '$good' | '$bin' score -"
check "light: margin without the commands module" 0 '"status":"ok"' nomod sh -c "printf '%s' '$plane' | '$bin' margin -"
check "light: help lists the module's commands" 0 'costmap +Isg over the map' nomod "$bin" --help
check "light: version" 0 '^slipnav [0-9]+\.[0-9]+\.[0-9]+$' nomod "$bin" --version
check "module: a command that needs it names where it looked" 1 "cannot load the commands module that runs 'plan' \\(.*/nonexistent/slipnav_commands\.so: not found" nomod "$bin" plan --help
check "module: a file that is no module" 1 "runs 'segment' \\($data/spec_example1\.json: " env SLIPNAV_COMMANDS_MODULE="$data/spec_example1.json" "$bin" segment --help
check "module: the module's help for its command" 0 '--planner TEXT' "$bin" plan --help
check "module: an unknown option of a module command" 1 'The following argument was not expected: --no-such-option' "$bin" costmap --no-such-option
# `segment` runs in the segment module: the perception libraries, none of the planning ones.
loaded=$(LD_DEBUG=libs "$bin" segment --help 2>&1 >/dev/null | grep -Eo 'calling init: [^ ]+' | tr '\n' ' ')
n=$((n + 1))
if grep -q 'slipnav_segment\.so' <<<"$loaded" && grep -q 'libslipnav_perception' <<<"$loaded" &&
   ! grep -Eq 'lib(ompl|fcl|ccd|ode)\.' <<<"$loaded"; then
  echo "ok   segment loads the segment module, without OMPL or FCL"
else
  echo "FAIL segment loads the segment module, without OMPL or FCL: $loaded"; fail=1
fi
libs=$(ldd "$bin" | grep -Eio 'lib(ompl|pcl|vtk|fcl|octo|ros|cairo|boost|tf2|sqlite|zstd|lz4)[^ ]*' | tr '\n' ' ')
n=$((n + 1))
if [ -n "$libs" ]; then echo "FAIL the tool links only the slip core, but also: $libs"; fail=1; else echo "ok   the tool links only the slip core"; fi

echo "$n checks"
exit $fail
