#!/usr/bin/env bash
# roslaunch (with its own rosmaster on a free port) brings up the node from the launch file of the
# build tree's ROS package, with the embedded cloud; the client checks its costmap and service.
# Usage: launch_test.sh <ros_package folder> <node_test client> <cloud file>
set -u
packages=$1 client=$2 cloud=$3
work=$(mktemp -d)
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$work ROS_PACKAGE_PATH=$packages
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1
launch_pid=
cleanup() {
  if [ -n "$launch_pid" ]; then
    kill -INT "$launch_pid" 2>/dev/null
    for _ in $(seq 100); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$launch_pid" 2>/dev/null
    wait "$launch_pid" 2>/dev/null
  fi
  rm -rf "$work"
}
trap cleanup EXIT
roslaunch -p "$port" slipnav slipnav.launch cloud:=/slipnav/cloud cloud_file:="$cloud" >"$work/launch.log" 2>&1 &
launch_pid=$!
timeout 300 "$client" --gtest_filter=NodeTest.CostmapFromTheCloudFileAtStart
rc=$?
[ "$rc" -eq 0 ] || { echo "--- roslaunch log"; tail -40 "$work/launch.log"; }
exit $rc
