// slipnav_ros: the node a ROS 1 navigation stack runs (docs/ros.md).

#include <ros/ros.h>

#include "node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "slipnav");
  ros::NodeHandle nh, pnh("~");
  try {
    slipnav::ros_node::SlipnavNode node(nh, pnh, slipnav::ros_node::ReadParams(pnh));
    ros::AsyncSpinner spinner(2);  // plan requests are served while a cloud is being processed
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("slipnav: %s", e.what());
    return 1;
  }
  return 0;
}
