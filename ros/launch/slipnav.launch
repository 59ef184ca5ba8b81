<!-- The slipnav node with its parameters (docs/ros.md):
       ROS_PACKAGE_PATH=$PWD/build/release/ros_package roslaunch slipnav slipnav.launch cloud:=/velodyne_points -->
<launch>
  <arg name="cloud" default="/points" />
  <arg name="cloud_file" default="" />
  <arg name="map_file" default="" />
  <arg name="fixed_frame" default="map" />
  <arg name="base_frame" default="base_link" />
  <arg name="window_m" default="0.0" />
  <arg name="robot" default="" />
  <arg name="resolution" default="0.1" />
  <arg name="headings" default="8" />
  <arg name="threshold" default="0.2" />
  <arg name="delta" default="rules" />
  <arg name="contact_set" default="false" />
  <node pkg="slipnav" type="slipnav_ros" name="slipnav" output="screen" required="true">
    <remap from="~cloud" to="$(arg cloud)" />
    <param name="cloud_file" value="$(arg cloud_file)" />
    <param name="map_file" value="$(arg map_file)" />
    <param name="fixed_frame" value="$(arg fixed_frame)" />
    <param name="base_frame" value="$(arg base_frame)" />
    <param name="window_m" value="$(arg window_m)" />
    <param name="robot" value="$(arg robot)" />
    <param name="resolution" value="$(arg resolution)" />
    <param name="headings" value="$(arg headings)" />
    <param name="threshold" value="$(arg threshold)" />
    <param name="delta" value="$(arg delta)" />
    <param name="contact_set" value="$(arg contact_set)" />
    <param name="planner" value="RRTConnect" />
    <param name="planning_time" value="2.0" />
    <param name="collision" value="true" />
  </node>
</launch>
