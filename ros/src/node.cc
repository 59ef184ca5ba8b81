// The slipnav ROS 1 node.

#include "node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "conversions.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/slip/io/robot_yaml.h"
#include "slipnav/traversability/costmap.h"

namespace slipnav::ros_node {
namespace {

template <class T>
T Param(const ros::NodeHandle& pnh, const std::string& name, T fallback) {
  T v = fallback;
  pnh.param(name, v, fallback);
  return v;
}

[[noreturn]] void Refuse(const std::string& name, const std::string& value, const std::string& why) {
  throw std::invalid_argument("~" + name + " = " + value + ": " + why);
}

Eigen::Isometry3d ToEigen(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  return T;
}

}  // namespace

NodeParams ReadParams(const ros::NodeHandle& pnh) {
  NodeParams p;
  p.fixed_frame = Param(pnh, "fixed_frame", p.fixed_frame);
  p.base_frame = Param(pnh, "base_frame", p.base_frame);
  p.robot_path = Param(pnh, "robot", p.robot_path);
  p.perception_config = Param(pnh, "perception_config", p.perception_config);
  p.cloud_file = Param(pnh, "cloud_file", p.cloud_file);
  p.map_file = Param(pnh, "map_file", p.map_file);
  p.planner = Param(pnh, "planner", p.planner);
  p.planning_time_s = Param(pnh, "planning_time", p.planning_time_s);
  p.threshold = Param(pnh, "threshold", p.threshold);
  p.resolution_m = Param(pnh, "resolution", p.resolution_m);
  p.headings = Param(pnh, "headings", p.headings);
  p.threads = Param(pnh, "threads", p.threads);
  p.delta = Param(pnh, "delta", p.delta);
  p.contact_set = Param(pnh, "contact_set", p.contact_set);
  p.model = Param(pnh, "model", p.model);
  p.tip_threshold = Param(pnh, "tip_threshold", p.tip_threshold);
  p.collision = Param(pnh, "collision", p.collision);
  p.window_m = Param(pnh, "window_m", p.window_m);
  p.max_points = Param(pnh, "max_points", p.max_points);
  p.tf_timeout_s = Param(pnh, "tf_timeout", p.tf_timeout_s);
  const auto num = [](double v) { return std::to_string(v); };
  if (p.fixed_frame.empty()) Refuse("fixed_frame", "''", "must name a frame");
  if (!(p.planning_time_s > 0.0)) Refuse("planning_time", num(p.planning_time_s), "must be > 0");
  if (!(p.threshold >= 0.0 && p.threshold <= 1.0)) Refuse("threshold", num(p.threshold), "must be in [0, 1]");
  if (!(p.tip_threshold >= -1.0 && p.tip_threshold <= 1.0))
    Refuse("tip_threshold", num(p.tip_threshold), "must be in [-1, 1] (negative: report tip-over, never reject)");
  if (!(p.resolution_m > 0.0)) Refuse("resolution", num(p.resolution_m), "must be > 0");
  if (p.headings < 1 || p.headings > 360) Refuse("headings", std::to_string(p.headings), "must be in [1, 360]");
  if (p.threads < 0) Refuse("threads", std::to_string(p.threads), "must be >= 0 (0: one per core)");
  if (p.delta != "rules" && p.delta != "mechanics") Refuse("delta", "'" + p.delta + "'", "must be rules or mechanics");
  if (!p.model.empty() && !traversability::ModelFromString(p.model))
    Refuse("model", "'" + p.model + "'", "must be paper, mechanics or contact-set");
  if (!(p.window_m >= 0.0)) Refuse("window_m", num(p.window_m), "must be >= 0 (0: the whole map)");
  if (p.max_points < 1) Refuse("max_points", std::to_string(p.max_points), "must be >= 1");
  const auto names = planner::PlannerNames();
  if (std::find(names.begin(), names.end(), p.planner) == names.end())
    Refuse("planner", "'" + p.planner + "'", "not one of the OMPL planners slipnav offers");
  if (!p.cloud_file.empty() && !p.map_file.empty()) Refuse("cloud_file", p.cloud_file, "give ~cloud_file or ~map_file, not both");
  return p;
}

SlipnavNode::SlipnavNode(ros::NodeHandle nh, ros::NodeHandle pnh, NodeParams params)
    : nh_(std::move(nh)), pnh_(std::move(pnh)), params_(std::move(params)),
      robot_(params_.robot_path.empty() ? slip::LazaroRobot() : slip::io::LoadRobotYaml(params_.robot_path)),
      tf_listener_(tf_),
      segmenter_(params_.perception_config.empty() ? perception::PerceptionConfig{}
                                                   : perception::LoadPerceptionConfig(params_.perception_config)) {
  evaluator_options_.isg_threshold = params_.threshold;
  evaluator_options_.model = !params_.model.empty()   ? *traversability::ModelFromString(params_.model)
                             : params_.contact_set     ? traversability::Model::kContactSet
                             : params_.delta == "mechanics" ? traversability::Model::kMechanics
                                                        : traversability::Model::kPaper;
  evaluator_options_.tip_threshold = params_.tip_threshold;
  costmap_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("costmap", 1, /*latch=*/true);
  for (int k = 0; k < params_.headings; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "costmap/heading_%02d", k);
    heading_pubs_.push_back(pnh_.advertise<nav_msgs::OccupancyGrid>(name, 1, true));
  }
  terrain_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("terrain", 1, true);
  plan_pub_ = pnh_.advertise<nav_msgs::Path>("plan", 1, true);
  plan_isg_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("plan_isg", 1, true);
  plan_srv_ = pnh_.advertiseService("make_plan", &SlipnavNode::OnMakePlan, this);
  if (!params_.map_file.empty()) {
    perception::SegmentResult seg;
    seg.map = maps::io::LoadTerrainMap(params_.map_file);
    UseTerrain(std::move(seg), ros::Time::now());
  } else if (!params_.cloud_file.empty()) {
    perception::ReadOptions ro;
    ro.origin = perception::OriginMode::kNone;  // the costmap is published in the cloud's own frame
    accumulated_ = perception::ReadCloud(params_.cloud_file, ro);
    Rebuild(ros::Time::now());
  }
  cloud_sub_ = pnh_.subscribe("cloud", 2, &SlipnavNode::OnCloud, this);
}

bool SlipnavNode::ToFixed(const std::string& frame, const ros::Time& stamp, const char* consequence,
                          Eigen::Isometry3d* T) const {
  if (frame.empty() || frame == params_.fixed_frame) {
    *T = Eigen::Isometry3d::Identity();
    return true;
  }
  std::string why;
  if (!tf_.canTransform(params_.fixed_frame, frame, stamp, ros::Duration(params_.tf_timeout_s), &why)) {
    ROS_WARN_THROTTLE(2.0, "slipnav: no transform %s <- %s at %.3f (%s): %s", params_.fixed_frame.c_str(),
                      frame.c_str(), stamp.toSec(), why.c_str(), consequence);
    return false;
  }
  *T = ToEigen(tf_.lookupTransform(params_.fixed_frame, frame, stamp).transform);
  return true;
}

void SlipnavNode::OnCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
  Eigen::Isometry3d T;
  if (!ToFixed(msg->header.frame_id, msg->header.stamp, "cloud skipped", &T)) return;
  perception::ReadOptions ro;
  ro.max_points = params_.max_points;
  ro.origin = perception::OriginMode::kNone;  // messages accumulate in the fixed frame: one frame for all
  perception::Cloud cloud;
  try {
    cloud = CloudFromMessage(*msg, T, ro);
  } catch (const perception::InputError& e) {
    ROS_WARN_THROTTLE(1.0, "slipnav: dropped a cloud: %s", e.what());
    return;
  }
  const std::size_t before = accumulated_.points.size();
  accumulated_.points.insert(accumulated_.points.end(), cloud.points.begin(), cloud.points.end());
  accumulated_.sensor_m = cloud.sensor_m;  // the newest scan's rays (ring gaps) start at its sensor
  if (!cloud.mu_s.empty() && accumulated_.mu_s.size() == before)
    accumulated_.mu_s.insert(accumulated_.mu_s.end(), cloud.mu_s.begin(), cloud.mu_s.end());
  else
    accumulated_.mu_s.clear();
  if (params_.window_m > 0.0) CropToWindow(msg->header.stamp);
  Rebuild(msg->header.stamp);
}

void SlipnavNode::CropToWindow(const ros::Time& stamp) {
  Eigen::Isometry3d T;
  if (!ToFixed(params_.base_frame, stamp, "the window is not applied to this cloud", &T)) return;
  const Eigen::Vector3d c = T.translation();
  const double half = 0.5 * params_.window_m;
  perception::Cloud kept;
  kept.sensor_m = accumulated_.sensor_m;
  const bool mu = accumulated_.mu_s.size() == accumulated_.points.size();
  for (std::size_t i = 0; i < accumulated_.points.size(); ++i) {
    const Eigen::Vector3f& p = accumulated_.points[i];
    if (std::abs(p.x() - c.x()) > half || std::abs(p.y() - c.y()) > half) continue;
    kept.points.push_back(p);
    if (mu) kept.mu_s.push_back(accumulated_.mu_s[i]);
  }
  accumulated_ = std::move(kept);
}

void SlipnavNode::Rebuild(const ros::Time& stamp) {
  if (accumulated_.points.empty()) return;
  const auto t0 = std::chrono::steady_clock::now();
  perception::SegmentResult seg;
  try {
    segmenter_.Segment(accumulated_, &seg);
  } catch (const std::exception& e) {
    ROS_WARN_THROTTLE(1.0, "slipnav: no terrain map from %zu points: %s", accumulated_.points.size(), e.what());
    return;
  }
  ROS_INFO("slipnav: %zu points -> %zu surfaces, %zu edges in %.3f s (voxels %.3f, normals %.3f, growing %.3f, "
           "refits %.3f, boundaries %.3f, edges %.3f)",
           accumulated_.points.size(), seg.map.surfaces().size(), seg.map.edges().size(), seg.times.total,
           seg.times.voxelize, seg.times.normals, seg.times.grow, seg.times.refine, seg.times.boundaries,
           seg.times.edges);
  UseTerrain(std::move(seg), stamp);
  ROS_INFO("slipnav: cloud to costmap in %.3f s",
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

void SlipnavNode::UseTerrain(perception::SegmentResult seg, const ros::Time& stamp) {
  visualization_msgs::MarkerArray markers;  // published with the costmap below
  markers.markers.push_back(ObstacleMarker(seg.occupancy, params_.fixed_frame, stamp));
  traversability::PoseEvaluatorOptions eo = evaluator_options_;
  if (params_.collision && !seg.occupancy.occupied_W.empty())
    eo.collision = std::make_shared<const traversability::BodyCollision>(seg.occupancy, traversability::BodyBoxFor(robot_));
  auto map = std::make_shared<const maps::TerrainMap>(std::move(seg.map));
  auto evaluator = std::make_shared<const traversability::PoseEvaluator>(map, robot_, eo);
  traversability::CostmapOptions co;
  co.resolution_m = params_.resolution_m;
  co.headings = params_.headings;
  co.threads = params_.threads;
  traversability::Costmap cm;
  try {
    cm = traversability::ComputeCostmap(*evaluator, co);
  } catch (const std::invalid_argument& e) {
    ROS_WARN_THROTTLE(1.0, "slipnav: no costmap: %s", e.what());
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    evaluator_ = evaluator;
  }
  std::string verdicts;
  for (std::size_t r = 0; r < cm.verdicts.size(); ++r)
    if (cm.verdicts[r] > 0)
      verdicts += " " + std::string(r == 0 ? "accepted" : traversability::ToString(static_cast<traversability::Rejection>(r))) +
                  " " + std::to_string(cm.verdicts[r]) + ";";
  ROS_INFO("slipnav: costmap %d x %d x %d headings; states by verdict:%s", cm.width, cm.height, cm.headings, verdicts.c_str());
  const visualization_msgs::MarkerArray terrain = TerrainMarkers(*map, params_.fixed_frame, stamp);
  markers.markers.insert(markers.markers.begin(), terrain.markers.begin(), terrain.markers.end());
  terrain_pub_.publish(markers);
  for (int k = 0; k < cm.headings; ++k)
    heading_pubs_[static_cast<std::size_t>(k)].publish(GridFromCostmap(cm, k, params_.threshold, params_.fixed_frame, stamp));
  costmap_pub_.publish(GridFromCostmap(cm, -1, params_.threshold, params_.fixed_frame, stamp));
}

bool SlipnavNode::PoseInFixed(const geometry_msgs::PoseStamped& in, planner::Pose2* out, std::string* why) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const std::string& frame = in.header.frame_id;
  if (!frame.empty() && frame != params_.fixed_frame) {
    if (!tf_.canTransform(params_.fixed_frame, frame, ros::Time(0), ros::Duration(params_.tf_timeout_s), why))
      return false;
    T = ToEigen(tf_.lookupTransform(params_.fixed_frame, frame, ros::Time(0)).transform);
  }
  const auto& q = in.pose.orientation;
  const Eigen::Quaterniond qn = q.w == 0 && q.x == 0 && q.y == 0 && q.z == 0 ? Eigen::Quaterniond::Identity()
                                                                            : Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized();
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  P.linear() = qn.toRotationMatrix();
  P.translation() = Eigen::Vector3d(in.pose.position.x, in.pose.position.y, in.pose.position.z);
  const Eigen::Isometry3d F = T * P;
  const Eigen::Vector3d heading = F.linear().col(0);
  *out = {F.translation().x(), F.translation().y(), std::atan2(heading.y(), heading.x())};
  return true;
}

bool SlipnavNode::OnMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res) {
  res.plan.header.frame_id = params_.fixed_frame;
  res.plan.header.stamp = ros::Time::now();
  std::shared_ptr<const traversability::PoseEvaluator> evaluator;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    evaluator = evaluator_;
  }
  if (!evaluator) {
    ROS_WARN("slipnav: make_plan: no terrain map yet (no cloud received)");
    return true;
  }
  planner::PlanRequest pr;
  std::string why;
  if (!PoseInFixed(req.start, &pr.start, &why) || !PoseInFixed(req.goal, &pr.goal, &why)) {
    ROS_WARN("slipnav: make_plan: no transform to %s: %s", params_.fixed_frame.c_str(), why.c_str());
    return true;
  }
  pr.planner = params_.planner;
  pr.time_s = params_.planning_time_s;
  const planner::PlanReport rep = planner::Plan(evaluator, pr);
  if (rep.status != planner::PlanStatus::kFound) {
    ROS_WARN("slipnav: make_plan: %s: %s", std::string(planner::ToString(rep.status)).c_str(), rep.message.c_str());
    return true;
  }
  res.plan = PathFromPlan(rep, evaluator->map(), params_.fixed_frame, res.plan.header.stamp);
  plan_pub_.publish(res.plan);
  plan_isg_pub_.publish(IsgMarkers(rep, evaluator->map(), params_.fixed_frame, res.plan.header.stamp));
  ROS_INFO("slipnav: make_plan: %zu states, %.2f m, minimum Isg %.3f", rep.path.size(), rep.length_m, *rep.min_isg);
  return true;
}

}  // namespace slipnav::ros_node
