#!/usr/bin/env bash
# A bad parameter is refused at start: the node exits non-zero, naming the parameter and its value.
# Usage: bad_param_test.sh <slipnav_ros>
set -u
node=$1
work=$(mktemp -d)
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$work ROSCONSOLE_STDOUT_LINE_BUFFERED=1
rosmaster --core -p "$port" >"$work/master.log" 2>&1 &
master=$!
trap 'kill $master 2>/dev/null; wait $master 2>/dev/null; rm -rf "$work"' EXIT
fail=0
check() {  # name, expected message, node arguments...
  local name=$1 want=$2; shift 2
  timeout 60 "$node" __name:=slipnav_$RANDOM "$@" >"$work/out" 2>&1; local rc=$?
  if [ "$rc" -eq 0 ] || ! grep -q -- "$want" "$work/out"; then
    echo "FAIL $name: exit $rc"; cat "$work/out"; fail=1
  else
    echo "ok   $name"
  fi
}
check "threshold out of range" "~threshold = 2.000000: must be in \[0, 1\]" _threshold:=2.0
check "unknown slip model" "~delta = 'fast': must be rules or mechanics" _delta:=fast
check "unknown planner" "~planner = 'Dijkstra'" _planner:=Dijkstra
check "no headings" "~headings = 0: must be in \[1, 360\]" _headings:=0
check "missing cloud file" "nothere.pcd" _cloud_file:=$work/nothere.pcd
exit $fail
