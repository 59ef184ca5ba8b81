#!/usr/bin/env bash
# The node's latency per cloud: for each cloud, a rosmaster on a free port and the node given the
# cloud (`~cloud_file`), and the node's own log line from the cloud in memory to the published
# costmap (segmentation, costmap over every heading, the messages published). Medians of RUNS.
#   scripts/ros-latency.sh [RUNS] CLOUD... (extra node parameters in NODE_ARGS, e.g. "_resolution:=0.2")
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
node=${SLIPNAV_ROS:-$root/build/release/slipnav_ros}
runs=3
[[ ${1:-} =~ ^[0-9]+$ ]] && { runs=$1; shift; }
printf '%-60s %8s %10s %s\n' cloud points latency_s "(each run)"
for cloud in "$@"; do
  times=()
  for _ in $(seq "$runs"); do
    work=$(mktemp -d)
    port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
    export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$work ROSCONSOLE_STDOUT_LINE_BUFFERED=1
    rosmaster --core -p "$port" >"$work/master.log" 2>&1 & master=$!
    sleep 1
    # shellcheck disable=SC2086
    "$node" _cloud_file:="$cloud" ${NODE_ARGS:-} >"$work/node.log" 2>&1 & pid=$!
    for _ in $(seq 600); do grep -q "cloud to costmap" "$work/node.log" && break; sleep 0.1; done
    kill "$pid" "$master"; wait "$pid" "$master" 2>/dev/null || true
    times+=("$(sed -n 's/.*cloud to costmap in \([0-9.]*\) s.*/\1/p' "$work/node.log")")
    points=$(sed -n 's/.*slipnav: \([0-9]*\) points ->.*/\1/p' "$work/node.log" | head -1)
    rm -rf "$work"
  done
  median=$(printf '%s\n' "${times[@]}" | sort -n | sed -n "$(( (runs + 1) / 2 ))p")
  printf '%-60s %8s %10s %s\n' "$(basename "$(dirname "$cloud")")/$(basename "$cloud")" "$points" "$median" "(${times[*]})"
done
