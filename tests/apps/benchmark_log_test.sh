#!/usr/bin/env bash
# `slipnav benchmark` writes OMPL benchmark logs that OMPL's own reader, ompl_benchmark_statistics
# (Debian's ompl-demos), turns into a database with every run and the slip properties.
# Usage: benchmark_log_test.sh <slipnav binary> <ompl_benchmark_statistics>
set -euo pipefail
bin=$(realpath "$1"); stats=$2
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
"$bin" benchmark --planners RRTConnect PRMstar --runs 2 --time 0.3 -o logs >out.txt 2>err.txt
ls logs/two_ramps.log logs/tab4_A_mu1.log logs/ramp_12deg.log >/dev/null
"$stats" logs/*.log -d bench.db >stats.txt 2>&1
/usr/bin/python3 - <<'PY'
import sqlite3, sys
db = sqlite3.connect("bench.db")
cols = [r[1] for r in db.execute("PRAGMA table_info(runs)")]
for c in ("min_isg", "recheck_passed", "rejected_isg_below_threshold", "solved", "approximate_solution", "time"):
    if c not in cols:
        sys.exit(f"column {c} missing from runs: {cols}")
n = db.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
if n != 12:
    sys.exit(f"expected 12 runs (3 scenes x 2 planners x 2), found {n}")
exps = db.execute("SELECT COUNT(*) FROM experiments").fetchone()[0]
if exps != 3:
    sys.exit(f"expected 3 experiments, found {exps}")
# min_isg is -1 without an exact solution; a path that passed the re-check has every state at or
# above the threshold, and one that failed it has some state below (or otherwise invalid).
bad = db.execute("SELECT COUNT(*) FROM runs WHERE recheck_passed = 1 AND min_isg < 0.2").fetchone()[0]
if bad:
    sys.exit(f"{bad} re-checked runs with a minimum Isg below the threshold")
nopath = db.execute("SELECT COUNT(*) FROM runs WHERE min_isg < 0 AND recheck_passed = 1").fetchone()[0]
if nopath:
    sys.exit(f"{nopath} runs without a path marked as re-checked")
solved = db.execute("SELECT COUNT(*) FROM runs WHERE recheck_passed = 1").fetchone()[0]
if solved == 0:
    sys.exit("no run found a path that passed the re-check")
print(f"ok: {n} runs in {exps} experiments, {solved} with a re-checked path, all with min Isg >= 0.2")
PY
# The same scene input as `slipnav plan --cloud`: a recorded cloud, segmented, with body collision.
# RRTConnect stops at its first path (tens of milliseconds here), so the generous time limit only
# keeps a loaded machine from turning a solvable query into a timeout.
scenes=$here/../../maps/data/scenes
"$bin" benchmark --cloud "$scenes/two-ramp.pcd" --start -2,-1.5,0 --goal 5.06,-1.5,0 --planners RRTConnect \
  --seed 1 --runs 2 --time 20 -o cloudlogs >out2.txt 2>err2.txt
"$stats" cloudlogs/two-ramp.log -d cloud.db >stats2.txt 2>&1
/usr/bin/python3 - <<'PY'
import sqlite3, sys
db = sqlite3.connect("cloud.db")
cols = [r[1] for r in db.execute("PRAGMA table_info(runs)")]
if "rejected_collision" not in cols:
    sys.exit(f"no collision count in the runs of a cloud scene: {cols}")
n = db.execute("SELECT COUNT(*) FROM runs WHERE solved = 1 AND recheck_passed = 1").fetchone()[0]
if n != 2:
    sys.exit(f"expected 2 solved, re-checked runs on the cloud scene, found {n}")
print("cloud scene: 2 runs solved and re-checked")
PY
