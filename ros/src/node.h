#pragma once
// The slipnav ROS 1 node: clouds in, slip costmaps, terrain markers and slip-aware plans out.

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nav_msgs/GetPlan.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "slipnav/perception/pipeline.h"
#include "slipnav/planner/planning.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::ros_node {

/// The node's parameters (private namespace), read and checked once at start.
struct NodeParams {
  std::string fixed_frame{"map"}, base_frame{"base_link"};
  std::string robot_path, perception_config, cloud_file, map_file;
  std::string planner{"RRTConnect"};
  double planning_time_s{2.0}, threshold{0.2}, resolution_m{0.1};
  double tip_threshold{0.2};  // tip-over margin below which a state is rejected (negative: never)
  int headings{8};
  int threads{0};  ///< threads of the costmap evaluation, 0: one per core
  std::string delta{"rules"};
  bool contact_set{false}, collision{true};
  std::string model;  // paper, mechanics or contact-set; empty: from delta and contact_set
  double window_m{0.0};  ///< 0: accumulate the whole map; else a square of this side around base_frame
  int max_points{2'000'000};
  double tf_timeout_s{0.5};
};

/// Reads the parameters. @throws std::invalid_argument naming the parameter and its value.
NodeParams ReadParams(const ros::NodeHandle& pnh);

class SlipnavNode {
 public:
  SlipnavNode(ros::NodeHandle nh, ros::NodeHandle pnh, NodeParams params);

 private:
  void OnCloud(const sensor_msgs::PointCloud2ConstPtr& msg);
  bool OnMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res);
  /// Segments the accumulated points, evaluates the costmap and publishes everything.
  void Rebuild(const ros::Time& stamp);
  void UseTerrain(perception::SegmentResult segment, const ros::Time& stamp);
  /// The transform fixed ← frame at the stamp; false, with a throttled warning saying `consequence`,
  /// when tf2 has none within ~tf_timeout.
  bool ToFixed(const std::string& frame, const ros::Time& stamp, const char* consequence, Eigen::Isometry3d* T) const;
  bool PoseInFixed(const geometry_msgs::PoseStamped& in, planner::Pose2* out, std::string* why) const;
  void CropToWindow(const ros::Time& stamp);

  ros::NodeHandle nh_, pnh_;
  NodeParams params_;
  slip::RobotModel robot_;
  traversability::PoseEvaluatorOptions evaluator_options_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  perception::Segmenter segmenter_;
  perception::Cloud accumulated_;  ///< the points so far, in the fixed frame
  std::mutex mutex_;                ///< the evaluator, between clouds and plan requests
  std::shared_ptr<const traversability::PoseEvaluator> evaluator_;
  ros::Subscriber cloud_sub_;
  ros::Publisher costmap_pub_, terrain_pub_, plan_pub_, plan_isg_pub_;
  std::vector<ros::Publisher> heading_pubs_;
  ros::ServiceServer plan_srv_;
};

}  // namespace slipnav::ros_node
