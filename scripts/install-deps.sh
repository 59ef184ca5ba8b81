#!/usr/bin/env bash
# Installs every build, test and benchmark dependency of slipnav from Debian 12 packages.
# This list is the one place where the project's dependencies are named.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config
  # slip core
  libeigen3-dev
  # file formats and the command line (slip/io, apps/)
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  # planning (planner/): OMPL 1.5 and the Boost libraries its CMake config links
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-program-options-dev
  ompl-demos  # ompl_benchmark_statistics, the reader of OMPL's benchmark logs (tested)
  # perception (perception/): liblzf for binary_compressed PCD output; PCL 1.13 for the benchmark's
  # reference chain and the format tests (the library does not link it); OctoMap 1.9 for the
  # occupancy map (maps/io); ROS 1 bag storage and sensor_msgs, which work without a ROS
  # installation (rosbag_storage's headers also include rcpputils and ament_index_cpp)
  liblzf-dev libpcl-dev liboctomap-dev librosbag-storage-dev libsensor-msgs-dev librcpputils-dev libament-index-cpp-dev
  libbz2-dev libroslz4-dev  # the bag check decompresses chunks as rosbag will
  libtf2-dev libgeometry-msgs-dev  # a bag's /tf and /tf_static bring each cloud into the fixed frame
  liblz4-dev libzstd-dev  # ROS 2 bags: MCAP chunks compressed with lz4 or zstd
  libsqlite3-dev  # ROS 2 bags in sqlite3 storage
  # body collision (traversability/)
  libfcl-dev
  # the ROS 1 node (ros/): roscpp, the message packages and tf2 with plain CMake (no catkin); a real
  # rosmaster for its tests, roslaunch for its launch file
  libroscpp-dev libnav-msgs-dev libvisualization-msgs-dev libgeometry-msgs-dev libtf2-ros-dev
  python3-rosmaster python3-roslaunch
  # RViz and the tools of its picture in docs/ros.md (scripts/ros-rviz-screenshot.sh)
  rviz xvfb imagemagick python3-rosservice python3-nav-msgs
  # the Python package (python/): pybind11 and Debian's python3 with numpy; Dask for the distributed
  # costmaps and benchmark campaigns; pytest for its tests
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-distributed python3-pytest
  python3-lz4 python3-zstandard  # the tests write MCAP bags with compressed chunks
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-cvxopt  # the independent convex solver the mechanics model is checked against
  # fuzzing of the readers (the fuzz preset): clang 14 and its libFuzzer runtime
  clang libclang-rt-14-dev
  # validation against a physics engine (bench/validation): MuJoCo 2.2 (its CMake config also
  # names the qhull headers) and Cairo for the plots
  libmujoco-dev libqhull-dev libcairo2-dev
)

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps.sh: run as root or install sudo" >&2; exit 1; }
  sudo="sudo"
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps.sh: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install-deps.sh: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
