#!/usr/bin/env bash
# Starts a rosmaster on a free port of 127.0.0.1 and the slipnav node, runs one test of the client
# against them, and stops both (whatever happens).
# Usage: run_node_test.sh <slipnav_ros> <node_test client> <gtest filter> [node parameters...]
set -u
node=$1 client=$2 filter=$3; shift 3
work=$(mktemp -d)
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$work ROSCONSOLE_STDOUT_LINE_BUFFERED=1
master_pid= node_pid=
cleanup() {
  [ -n "$node_pid" ] && kill "$node_pid" 2>/dev/null && wait "$node_pid" 2>/dev/null
  [ -n "$master_pid" ] && kill "$master_pid" 2>/dev/null && wait "$master_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
rosmaster --core -p "$port" >"$work/master.log" 2>&1 &
master_pid=$!
for _ in $(seq 100); do
  python3 -c "import xmlrpc.client as x; x.ServerProxy('$ROS_MASTER_URI').getPid('/t')" >/dev/null 2>&1 && break
  sleep 0.1
done
"$node" "$@" >"$work/node.log" 2>&1 &
node_pid=$!
timeout 300 "$client" --gtest_filter="$filter"
rc=$?
if ! kill -0 "$node_pid" 2>/dev/null; then echo "FAIL: the node died"; rc=1; fi
[ "$rc" -eq 0 ] || { echo "--- node log"; tail -40 "$work/node.log"; }
exit $rc
