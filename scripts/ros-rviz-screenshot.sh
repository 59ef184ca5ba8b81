#!/usr/bin/env bash
# RViz under Xvfb with the shipped config on the embedded scene: the node (from the build tree)
# with the two-ramp cloud, a make_plan call from the scene's start to its goal, then a screenshot.
#   scripts/ros-rviz-screenshot.sh [build/release] [docs/ros-rviz.png]
# Needs Debian's rviz, xvfb, python3-rosservice and imagemagick.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath "${1:-$root/build/release}")
out=$(realpath -m "${2:-$root/docs/ros-rviz.png}")
work=$(mktemp -d)
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
display=:$((90 + RANDOM % 100))
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$work DISPLAY=$display
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null; rm -rf "$work"' EXIT
Xvfb "$display" -screen 0 1100x720x24 >"$work/xvfb.log" 2>&1 & pids+=($!)
rosmaster --core -p "$port" >"$work/master.log" 2>&1 & pids+=($!)
sleep 2
"$build/slipnav_ros" _cloud_file:="$root/maps/data/scenes/two-ramp.pcd" >"$work/node.log" 2>&1 & pids+=($!)
for _ in $(seq 60); do grep -q "cloud to costmap" "$work/node.log" && break; sleep 0.5; done
pose() { echo "{header: {frame_id: map}, pose: {position: {x: $1, y: $2, z: 0.0}, orientation: {w: 1.0}}}"; }
rosservice call /slipnav/make_plan "{start: $(pose -2.0 -1.5), goal: $(pose 5.06 -1.5), tolerance: 0.0}" \
  >"$work/plan.txt"
rviz -d "$build/ros_package/slipnav/rviz/slipnav.rviz" >"$work/rviz.log" 2>&1 & pids+=($!)
sleep 20
import -display "$display" -window root "$out"
echo "wrote $out ($(grep -c 'position' "$work/plan.txt") plan poses)"
