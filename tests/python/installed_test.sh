#!/usr/bin/env bash
# `cmake --install` of the build tree into a fresh prefix; the package imported from the prefix's
# site folder alone scores a configuration and runs the installed command-line tool.
set -euo pipefail
build=$1
python=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix/install.log"
site=$(ls -d "$prefix"/lib/python3.*/dist-packages)
test -f "$site/slipnav/__init__.py"
cd "$prefix"
env -u PYTHONPATH PYTHONPATH="$site" "$python" - "$prefix" <<'PY'
import math, os, sys
import slipnav, slipnav.distributed as sd
prefix = sys.argv[1]
assert slipnav.__file__.startswith(prefix), slipnav.__file__
out = slipnav.score({"s1_pitch_rad": math.radians(10), "s2_pitch_rad": math.radians(10),
                     "robot_pitch_rad": math.radians(10), "s1_mu_s": 0.6, "s2_mu_s": 0.6})
expected = 1 - math.tan(math.radians(10)) / 0.6
assert abs(out["Isg"][0] - expected) < 1e-9, (out["Isg"], expected)
cli = sd.cli_path()
assert cli == os.path.join(prefix, "bin", "slipnav"), cli
print("installed package OK:", slipnav.__file__, cli)
PY
# The installed tool: a light command, and those that load the installed commands module ...
printf '%s' '{"s1":{"roll_deg":5,"mu_s":0.6},"s2":{"roll_deg":8,"mu_s":0.6},"robot_pose":{"roll_deg":6}}' |
  env -u LD_LIBRARY_PATH "$prefix/bin/slipnav" score - | grep -q '"status":"ok"'
test -f "$prefix/lib/slipnav/slipnav_commands.so"
# (the outputs captured first: grep -q stops reading, and pipefail would count the writer's SIGPIPE)
help=$(env -u LD_LIBRARY_PATH "$prefix/bin/slipnav" plan --help)
grep -q -- '--planner' <<<"$help"
scenes=$(env -u LD_LIBRARY_PATH "$prefix/bin/slipnav" generate --list)
grep -q 'two-ramp' <<<"$scenes"
# ... and `segment`, in the installed segment module.
test -f "$prefix/lib/slipnav/slipnav_segment.so"
help=$(env -u LD_LIBRARY_PATH "$prefix/bin/slipnav" segment --help)
grep -q -- '--up' <<<"$help"
echo "installed tool OK: $prefix/bin/slipnav, $prefix/lib/slipnav/slipnav_commands.so and slipnav_segment.so"
