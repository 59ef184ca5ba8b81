// A bag from a moving robot: the generated two-ramp scene seen by the LiDAR simulator from six
// poses along a drive, each scan stored in the sensor's frame with the robot's motion on /tf
// (odom → base_link, sampled between the scans) and the sensor's mounting on /tf_static. Read with
// the bag's TF, the clouds must land on the simulator's world points and the terrain map must meet
// the perception accuracy targets against the scene's ground truth; read as recorded (--no-tf) they
// smear, and the map does not.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include <Eigen/Geometry>
#include <rosbag/bag.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/perception/cloud.h"
#include "slipnav/perception/pipeline.h"
#include "slipnav/slip/conventions.h"

namespace slipnav::perception {
namespace {

constexpr double kT0 = 100.0;                                // the first scan's stamp [s]
const Eigen::Vector3d kMount_B{0.2, 0.0, 0.6};               // the sensor on the robot
const Eigen::Vector3d kVelocity_W{0.35, 0.08, 0.0};          // the robot's drive [m/s]
constexpr double kYawRate = 0.12;                            // [rad/s]

// The robot's base at time t: linear in translation, constant yaw rate, so that tf2's
// interpolation (linear, slerp) between any two samples of it is exact.
Eigen::Isometry3d Base(const Eigen::Vector3d& b0, double yaw0, double t) {
  return Eigen::Translation3d(b0 + kVelocity_W * (t - kT0)) * Eigen::AngleAxisd(yaw0 + kYawRate * (t - kT0), Eigen::Vector3d::UnitZ());
}

geometry_msgs::TransformStamped Stamped(const std::string& parent, const std::string& child, double t,
                                        const Eigen::Isometry3d& T) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = ros::Time(t);
  m.header.frame_id = parent;
  m.child_frame_id = child;
  const Eigen::Quaterniond q(T.rotation());
  m.transform.translation.x = T.translation().x();
  m.transform.translation.y = T.translation().y();
  m.transform.translation.z = T.translation().z();
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  m.transform.rotation.w = q.w();
  return m;
}

sensor_msgs::PointCloud2 Message(const std::vector<Eigen::Vector3f>& points_S, double t) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = ros::Time(t);
  msg.header.frame_id = "lidar";
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(points_S.size());
  const char* names[3] = {"x", "y", "z"};
  for (std::uint32_t k = 0; k < 3; ++k) {
    sensor_msgs::PointField f;
    f.name = names[k];
    f.offset = 4 * k;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    msg.fields.push_back(f);
  }
  msg.point_step = 12;
  msg.row_step = 12 * msg.width;
  msg.data.resize(msg.row_step);
  for (std::size_t i = 0; i < points_S.size(); ++i) std::memcpy(&msg.data[12 * i], points_S[i].data(), 12);
  return msg;
}

struct Drive {
  std::string bag;
  std::vector<Eigen::Vector3f> points_W;      // the simulator's returns, scan after scan
  std::vector<std::int32_t> truth_surface;    // their true surfaces
  std::size_t first_scan_points{0};
};

// Six scans along the drive, then the first scan again stamped after the last transform (no
// transform at its stamp: skipped with TF).
Drive WriteDriveBag(const maps::GeneratedScene& scene, const std::string& path) {
  Drive d{path, {}, {}, 0};
  const Eigen::Vector3d b0 = scene.sensors.front().position_W - Eigen::Vector3d(1.0, 0.3, 0.0) - kMount_B;
  const double yaw0 = scene.sensors.front().yaw_rad;
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  tf2_msgs::TFMessage mount;
  mount.transforms.push_back(Stamped("base_link", "lidar", kT0 - 0.25, Eigen::Isometry3d(Eigen::Translation3d(kMount_B))));
  bag.write("/tf_static", ros::Time(kT0 - 0.25), mount);
  std::vector<Eigen::Vector3f> first_S;
  for (int k = 0; k < 6; ++k) {
    const double t = kT0 + k;
    for (double dt : {-0.25, 0.25}) {  // the motion sampled around each scan, never at it
      tf2_msgs::TFMessage m;
      m.transforms.push_back(Stamped("odom", "base_link", t + dt, Base(b0, yaw0, t + dt)));
      bag.write("/tf", ros::Time(t + dt), m);
    }
    const Eigen::Isometry3d T_W_S = Base(b0, yaw0, t) * Eigen::Translation3d(kMount_B);
    maps::SensorPose pose;
    pose.position_W = T_W_S.translation();
    pose.yaw_rad = yaw0 + kYawRate * k;
    const maps::SampledCloud scan = maps::SampleLidar(scene.truth, {pose}, scene.lidar, 40 + k);
    std::vector<Eigen::Vector3f> points_S;
    for (const Eigen::Vector3f& p : scan.points_W) points_S.push_back((T_W_S.inverse() * p.cast<double>()).cast<float>());
    bag.write("/points", ros::Time(t), Message(points_S, t));
    d.points_W.insert(d.points_W.end(), scan.points_W.begin(), scan.points_W.end());
    d.truth_surface.insert(d.truth_surface.end(), scan.truth_surface.begin(), scan.truth_surface.end());
    if (k == 0) {
      first_S = points_S;
      d.first_scan_points = points_S.size();
    }
  }
  bag.write("/points", ros::Time(kT0 + 10.0), Message(first_S, kT0 + 10.0));
  bag.close();
  return d;
}

// True surfaces over 0.25 m² (slip-model.md's accuracy target) whose points, matched by vote, lie
// on a detected surface with its normal within 0.5° of the truth; and how many there are.
std::pair<int, int> AccurateSurfaces(const maps::TerrainMap& truth, const std::vector<std::int32_t>& truth_surface,
                                     const SegmentResult& r) {
  std::vector<std::map<std::int32_t, int>> votes(truth.surfaces().size());
  for (std::size_t i = 0; i < truth_surface.size(); ++i)
    if (truth_surface[i] >= 0 && r.point_surface[i] >= 0) ++votes[truth_surface[i]][r.point_surface[i]];
  int accurate = 0, considered = 0;
  for (std::size_t t = 0; t < truth.surfaces().size(); ++t) {
    if (truth.surfaces()[t].area_m2 < 0.25 || votes[t].empty()) continue;
    ++considered;
    std::int32_t best = -1;
    int most = 0;
    for (const auto& [d, n] : votes[t])
      if (n > most) most = n, best = d;
    const double cos_angle = std::abs(truth.surfaces()[t].n_W.dot(r.map.surfaces()[best].n_W));
    if (slip::RadToDeg(std::acos(std::min(1.0, cos_angle))) <= 0.5) ++accurate;
  }
  return {accurate, considered};
}

TEST(BagWithTf, AMovingRobotsScansBecomeOneMap) {
  const maps::GeneratedScene scene = maps::MakeGeneratedScene("two-ramp");
  const std::string path = (std::filesystem::temp_directory_path() / "slipnav_drive_tf.bag").string();
  const Drive drive = WriteDriveBag(scene, path);

  ReadOptions with_tf;
  with_tf.topic = "/points";
  ReadReport report;
  const Cloud cloud = ReadCloud(path, with_tf, &report);
  EXPECT_EQ(report.fixed_frame, "odom");  // the root of odom → base_link → lidar
  EXPECT_EQ(report.messages, 7);
  EXPECT_EQ(report.skipped_no_transform, 1);
  ASSERT_EQ(cloud.points.size(), drive.points_W.size());
  double worst_m = 0.0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i)
    worst_m = std::max(worst_m, static_cast<double>((cloud.points[i] - drive.points_W[i]).norm()));
  EXPECT_LT(worst_m, 1e-4) << "the clouds in odom against the simulator's world points";

  PerceptionConfig config;
  config.gravity = ParseGravity("none");  // odom is level here
  const auto [accurate, considered] = AccurateSurfaces(scene.truth, drive.truth_surface, SegmentCloud(cloud, config));
  EXPECT_GE(considered, 4);
  EXPECT_EQ(accurate, considered) << "every true surface found, its normal within 0.5°";

  // As recorded, each scan in the sensor's frame of its moment: a smear of six poses.
  ReadOptions as_recorded = with_tf;
  as_recorded.use_tf = false;
  const Cloud smear = ReadCloud(path, as_recorded, &report);
  EXPECT_TRUE(report.fixed_frame.empty());
  ASSERT_EQ(smear.points.size(), drive.points_W.size() + drive.first_scan_points);
  std::vector<std::int32_t> labels = drive.truth_surface;
  labels.insert(labels.end(), drive.truth_surface.begin(), drive.truth_surface.begin() + drive.first_scan_points);
  const SegmentResult smeared = SegmentCloud(smear, config);
  const auto [accurate_smeared, considered_smeared] = AccurateSurfaces(scene.truth, labels, smeared);
  EXPECT_LT(accurate_smeared, considered_smeared) << "without the bag's TF the map misses the targets";
  std::printf("with TF: points within %.2g m of the truth, %d of %d surfaces within 0.5 deg; as recorded: %zu "
              "surfaces for %zu, %d of %d within 0.5 deg\n",
              worst_m, accurate, considered, smeared.map.surfaces().size(), scene.truth.surfaces().size(),
              accurate_smeared, considered_smeared);

  // A fixed frame the tree does not have: every cloud skipped, and the message says so.
  ReadOptions elsewhere = with_tf;
  elsewhere.fixed_frame = "map";
  try {
    ReadCloud(path, elsewhere);
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has a transform to 'map'"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace slipnav::perception
