// The slipnav ROS node against a real rosmaster (started by run_node_test.sh on a free port): the
// embedded two-ramp cloud published in a sensor frame with its transform gives a costmap that agrees
// with direct pose evaluations of the same terrain map, with map_server's reading of the thresholds;
// make_plan avoids the steep ramp; bad messages are dropped and the node goes on; a bag played into
// it gives the command line's costmap.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "slipnav/perception/pipeline.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace {

using slipnav::perception::Cloud;

constexpr double kThreshold = 0.2, kResolution = 0.1;
constexpr int kHeadings = 8;
const Eigen::Vector3d kSensorInMap(1.0, 2.0, 0.0);  // the sensor frame's origin in the map frame

// x, y, z as float32 records of 16 bytes (4 of padding), unorganized.
sensor_msgs::PointCloud2 Message(const std::vector<Eigen::Vector3f>& points, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 m;
  m.header.frame_id = "lidar";
  m.header.stamp = stamp;
  m.height = 1;
  m.width = static_cast<std::uint32_t>(points.size());
  for (const char* name : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = static_cast<std::uint32_t>(4 * m.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.point_step = 16;
  m.row_step = m.point_step * m.width;
  m.data.assign(m.row_step, 0);
  for (std::size_t i = 0; i < points.size(); ++i) std::memcpy(&m.data[16 * i], points[i].data(), 12);
  return m;
}

// The embedded scene's points in the sensor frame.
std::vector<Eigen::Vector3f> SensorPoints() {
  const Cloud c = slipnav::perception::ReadCloud(SLIPNAV_SCENE_DIR "/two-ramp.pcd");
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : c.points) out.push_back(p - kSensorInMap.cast<float>());
  return out;
}

Eigen::Isometry3d SensorToMap() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = kSensorInMap;
  return T;
}

class NodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/slipnav/cloud", 4);
    costmap_sub_ = nh_.subscribe("/slipnav/costmap", 4, &NodeTest::OnCostmap, this);
    geometry_msgs::TransformStamped t;
    t.header.frame_id = "map";
    t.header.stamp = ros::Time::now();
    t.child_frame_id = "lidar";
    t.transform.translation.x = kSensorInMap.x();
    t.transform.translation.y = kSensorInMap.y();
    t.transform.translation.z = kSensorInMap.z();
    t.transform.rotation.w = 1.0;
    tf_.sendTransform(t);
    for (int i = 0; i < 200 && cloud_pub_.getNumSubscribers() == 0; ++i) Spin(0.05);
    ASSERT_GT(cloud_pub_.getNumSubscribers(), 0u) << "the node did not subscribe to /slipnav/cloud";
  }
  void OnCostmap(const nav_msgs::OccupancyGridConstPtr& g) { last_ = g; }
  void Spin(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      ros::spinOnce();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // Publishes and waits for the costmap stamped with the message's stamp; null after the timeout.
  nav_msgs::OccupancyGridConstPtr PublishAndWait(const sensor_msgs::PointCloud2& m, double timeout_s = 60.0) {
    cloud_pub_.publish(m);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      Spin(0.05);
      if (last_ && last_->header.stamp == m.header.stamp) return last_;
    }
    return nullptr;
  }
  ros::NodeHandle nh_;
  ros::Publisher cloud_pub_;
  ros::Subscriber costmap_sub_;
  tf2_ros::StaticTransformBroadcaster tf_;
  nav_msgs::OccupancyGridConstPtr last_;
};

// map_server's reading of a costmap value (mode scale, negate 0, occupied_thresh = 1 − threshold,
// free_thresh = 0.1) as the node documents it: −1 unknown, 100 lethal where Isg < threshold.
int MapServerValue(double isg) {
  if (std::isnan(isg)) return -1;
  if (isg < kThreshold) return 100;
  const double p = (255.0 - static_cast<double>(std::lround(255.0 * isg))) / 255.0;
  if (p < 0.1) return 0;
  return static_cast<int>(std::min(99L, std::lround(99.0 * (p - 0.1) / ((1.0 - kThreshold) - 0.1))));
}

TEST_F(NodeTest, CostmapMatchesDirectEvaluationsAndMakePlanAvoidsTheSteepRamp) {
  const sensor_msgs::PointCloud2 msg = Message(SensorPoints(), ros::Time(1000.0));
  const nav_msgs::OccupancyGridConstPtr grid = PublishAndWait(msg);
  ASSERT_TRUE(grid) << "no costmap within 60 s";
  // The same terrain map, built here from the same message and transform.
  slipnav::perception::PointCloud2View view;
  view.width = msg.width;
  view.point_step = msg.point_step;
  view.row_step = msg.row_step;
  for (const auto& f : msg.fields) view.fields.push_back({f.name, f.offset, f.datatype, f.count});
  view.data = msg.data.data();
  view.data_size = msg.data.size();
  const auto seg = slipnav::perception::SegmentCloud(slipnav::perception::DecodePointCloud2(view, SensorToMap(), {}, "test"), {});
  auto map = std::make_shared<const slipnav::maps::TerrainMap>(seg.map);
  slipnav::traversability::PoseEvaluatorOptions eo;
  eo.collision = std::make_shared<const slipnav::traversability::BodyCollision>(
      seg.occupancy, slipnav::traversability::BodyBoxFor(slipnav::slip::LazaroRobot()));
  const slipnav::traversability::PoseEvaluator ev(map, slipnav::slip::LazaroRobot(), eo);
  EXPECT_EQ(grid->header.frame_id, "map");
  EXPECT_NEAR(grid->info.resolution, kResolution, 1e-6);
  EXPECT_NEAR(grid->info.origin.position.x, map->min_xy().x(), 1e-9);
  EXPECT_NEAR(grid->info.origin.position.y, map->min_xy().y(), 1e-9);
  int lethal = 0, free = 0, unknown = 0;
  for (std::uint32_t r = 0; r < grid->info.height; r += 3)
    for (std::uint32_t c = 0; c < grid->info.width; c += 3) {
      const double x = grid->info.origin.position.x + (c + 0.5) * kResolution;
      const double y = grid->info.origin.position.y + (r + 0.5) * kResolution;
      double worst = std::nan("");
      if (map->SurfaceAt(x, y) != slipnav::maps::kNoSurface) {
        worst = 1.0;
        for (int k = 0; k < kHeadings; ++k) {
          const auto v = ev.Evaluate(x, y, 2.0 * M_PI * k / kHeadings);
          const bool isg_verdict = v.valid() || v.rejection == slipnav::traversability::Rejection::kBelowThreshold;
          worst = std::min(worst, isg_verdict ? static_cast<double>(static_cast<float>(v.isg)) : 0.0);
        }
      }
      const int got = grid->data[r * grid->info.width + c];
      ASSERT_EQ(got, MapServerValue(worst)) << "cell (" << r << ", " << c << ") at " << x << ", " << y;
      lethal += got == 100;
      free += got == 0;
      unknown += got == -1;
    }
  EXPECT_GT(lethal, 50);
  EXPECT_GT(free, 50);
  EXPECT_GT(unknown, 0);

  ros::ServiceClient make_plan = nh_.serviceClient<nav_msgs::GetPlan>("/slipnav/make_plan");
  ASSERT_TRUE(make_plan.waitForExistence(ros::Duration(10.0)));
  nav_msgs::GetPlan srv;
  srv.request.start.header.frame_id = "map";
  srv.request.start.pose.position.x = -2.0;
  srv.request.start.pose.position.y = -1.5;
  srv.request.start.pose.orientation.w = 1.0;
  srv.request.goal = srv.request.start;
  srv.request.goal.pose.position.x = 0.5 / std::tan(8.0 * M_PI / 180.0) + 1.5;  // beyond the plateau
  ASSERT_TRUE(make_plan.call(srv));
  ASSERT_GT(srv.response.plan.poses.size(), 10u);
  double max_y = -1e9;
  for (const auto& p : srv.response.plan.poses) {
    const double yaw = 2.0 * std::atan2(p.pose.orientation.z, p.pose.orientation.w);
    const auto v = ev.Evaluate(p.pose.position.x, p.pose.position.y, yaw);
    ASSERT_TRUE(v.valid()) << p.pose.position.x << ", " << p.pose.position.y << ": " << slipnav::traversability::ToString(v.rejection);
    EXPECT_GE(v.isg, kThreshold);
    max_y = std::max(max_y, p.pose.position.y);
  }
  EXPECT_GT(max_y, 0.0) << "the path should detour over the gentle ramp (y > 0)";
  // A goal on the steep ramp (Isg < 0.2 there): an empty plan.
  srv.request.goal.pose.position.x = 2.9;
  ASSERT_TRUE(make_plan.call(srv));
  EXPECT_TRUE(srv.response.plan.poses.empty());
}

TEST_F(NodeTest, BadMessagesAreDroppedAndTheNextGoodCloudIsProcessed) {
  const std::vector<Eigen::Vector3f> good_points = SensorPoints();
  double t = 2000.0;
  auto bad_then_good = [&](const std::string& what, sensor_msgs::PointCloud2 bad) {
    bad.header.stamp = ros::Time(t += 1.0);
    EXPECT_FALSE(PublishAndWait(bad, 3.0)) << what << ": a costmap was published for a bad message";
    EXPECT_TRUE(PublishAndWait(Message(good_points, ros::Time(t += 1.0)))) << what << ": no costmap for the good cloud after it";
  };
  const sensor_msgs::PointCloud2 good = Message(good_points, ros::Time(t));
  sensor_msgs::PointCloud2 m = good;
  m.fields.pop_back();  // no z
  bad_then_good("no z field", m);
  m = good;
  m.point_step = 8;  // records overlap the fields
  bad_then_good("point_step smaller than the fields", m);
  m = good;
  m.row_step = m.point_step;  // disagrees with width
  bad_then_good("row_step below width x point_step", m);
  m = good;
  m.width += 1000;  // beyond the data
  bad_then_good("width x height beyond the data", m);
  m = Message(std::vector<Eigen::Vector3f>(500, Eigen::Vector3f::Constant(std::nanf(""))), ros::Time(0));
  bad_then_good("every point NaN", m);
  m = Message({}, ros::Time(0));
  bad_then_good("empty", m);
  m = good;
  m.is_bigendian = 1;
  bad_then_good("big-endian", m);
  m = good;
  m.header.frame_id = "nowhere";  // no transform to the fixed frame: skipped after ~tf_timeout
  bad_then_good("a frame tf2 cannot resolve", m);
  m = Message(std::vector<Eigen::Vector3f>(200001, Eigen::Vector3f(1, 2, 3)), ros::Time(0));
  bad_then_good("more points than ~max_points", m);
  ros::ServiceClient make_plan = nh_.serviceClient<nav_msgs::GetPlan>("/slipnav/make_plan");
  EXPECT_TRUE(make_plan.waitForExistence(ros::Duration(5.0))) << "the node is gone";
}

// A ROS 1 bag of the scene, written here and played into the node message by message (a C++
// player over rosbag's own reader), gives the costmap `slipnav costmap` computes from the same cloud.
TEST_F(NodeTest, BagPlayedIntoTheNodeGivesTheCostmapOfTheCommandLine) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("slipnav_bag_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  const Cloud cloud = slipnav::perception::ReadCloud(SLIPNAV_SCENE_DIR "/two-ramp.pcd");
  slipnav::perception::WritePointCloud2Bag(dir + "/scene.bag", "/points", {cloud}, "map");
  rosbag::Bag bag(dir + "/scene.bag", rosbag::bagmode::Read);
  nav_msgs::OccupancyGridConstPtr grid;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/points"))) {
    sensor_msgs::PointCloud2ConstPtr msg = m.instantiate<sensor_msgs::PointCloud2>();
    ASSERT_TRUE(msg);
    grid = PublishAndWait(*msg);
  }
  ASSERT_TRUE(grid) << "no costmap for the bag's message";
  const std::string cmd = std::string(SLIPNAV_CLI) + " costmap --cloud " SLIPNAV_SCENE_DIR "/two-ramp.pcd --resolution " +
                          std::to_string(kResolution) + " --headings " + std::to_string(kHeadings) + " -o " + dir +
                          "/cm > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream raw(dir + "/cm/layers.f32", std::ios::binary);
  std::vector<float> worst(static_cast<std::size_t>(grid->info.width) * grid->info.height);
  raw.read(reinterpret_cast<char*>(worst.data()), static_cast<std::streamsize>(worst.size() * sizeof(float)));
  ASSERT_TRUE(raw) << "layers.f32 smaller than the node's grid";
  for (std::size_t i = 0; i < worst.size(); ++i)
    ASSERT_EQ(grid->data[i], MapServerValue(worst[i])) << "cell " << i << " of " << grid->info.width << " x " << grid->info.height;
  std::filesystem::remove_all(dir);
}

// With ~window_m the map keeps a square of that side around the robot (base_link from tf).
TEST_F(NodeTest, RollingWindowAroundTheRobot) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = "map";
  t.header.stamp = ros::Time::now();
  t.child_frame_id = "base_link";
  t.transform.translation.x = -1.0;
  t.transform.translation.y = -1.5;
  t.transform.rotation.w = 1.0;
  tf2_ros::StaticTransformBroadcaster base_tf;
  base_tf.sendTransform(t);
  Spin(0.5);
  const nav_msgs::OccupancyGridConstPtr grid = PublishAndWait(Message(SensorPoints(), ros::Time(3000.0)));
  ASSERT_TRUE(grid);
  const double w = grid->info.width * kResolution, h = grid->info.height * kResolution;
  EXPECT_LE(w, 4.0 + 2 * kResolution);
  EXPECT_LE(h, 4.0 + 2 * kResolution);
  EXPECT_GE(grid->info.origin.position.x, -1.0 - 2.0 - kResolution);
  EXPECT_LE(grid->info.origin.position.x + w, -1.0 + 2.0 + 2 * kResolution);
  EXPECT_GE(grid->info.origin.position.y, -1.5 - 2.0 - kResolution);
  EXPECT_GT(w, 3.0);  // the ground around the robot is there
}

// Started with a cloud file or a terrain map (by roslaunch, or directly): the costmap is there
// (latched) without any message, and so is make_plan.
TEST_F(NodeTest, CostmapFromTheCloudFileAtStart) {
  for (int i = 0; i < 1200 && !last_; ++i) Spin(0.05);
  ASSERT_TRUE(last_) << "no latched costmap from ~cloud_file or ~map_file";
  EXPECT_EQ(last_->header.frame_id, "map");
  EXPECT_GT(last_->info.width * last_->info.height, 1000u);
  ros::ServiceClient make_plan = nh_.serviceClient<nav_msgs::GetPlan>("/slipnav/make_plan");
  EXPECT_TRUE(make_plan.waitForExistence(ros::Duration(5.0)));
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "slipnav_node_test", ros::init_options::AnonymousName);
  ros::NodeHandle nh;  // starts the node's connection to the master
  return RUN_ALL_TESTS();
}
