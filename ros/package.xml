<?xml version="1.0"?>
<!-- So that roslaunch finds slipnav_ros: CMake lays out this package in the build tree
     (build/<preset>/ros_package/slipnav) and the install tree (share/slipnav/ros_package/slipnav). -->
<package format="2">
  <name>slipnav</name>
  <version>0.1.0</version>
  <description>Slip-aware costmaps and planning for wheeled robots over recorded point clouds.</description>
  <maintainer email="slipnav@example.org">slipnav</maintainer>
  <license>MIT</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
</package>
