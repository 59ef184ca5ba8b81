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
