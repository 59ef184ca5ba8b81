// BagTransforms: /tf and /tf_static of a ROS 1 bag into a tf2::BufferCore.

#include "bag_tf.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>

#include "byte_reader.h"
#include "slipnav/perception/cloud.h"

namespace slipnav::perception::internal {
namespace {

// tf2_msgs/TFMessage: TransformStamped[] (header: seq, stamp, frame_id; child_frame_id; translation
// x y z; rotation x y z w).
bool ParseTfMessage(const std::uint8_t* data, std::uint64_t size, std::vector<geometry_msgs::TransformStamped>* out) {
  ByteReader c{data, size};
  std::uint32_t n = 0;
  if (!c.Int(&n) || n > c.left / 76) return false;  // a transform takes ≥ 76 bytes
  for (std::uint32_t k = 0; k < n; ++k) {
    geometry_msgs::TransformStamped t;
    double v[7];
    if (!c.Int(&t.header.seq) || !c.Int(&t.header.stamp.sec) || !c.Int(&t.header.stamp.nsec) ||
        !c.String(&t.header.frame_id) || !c.String(&t.child_frame_id))
      return false;
    for (double& x : v)
      if (!c.Int(&x)) return false;
    t.transform.translation.x = v[0];
    t.transform.translation.y = v[1];
    t.transform.translation.z = v[2];
    t.transform.rotation.x = v[3];
    t.transform.rotation.y = v[4];
    t.transform.rotation.z = v[5];
    t.transform.rotation.w = v[6];
    out->push_back(std::move(t));
  }
  return true;
}

std::string StripSlash(const std::string& f) { return !f.empty() && f.front() == '/' ? f.substr(1) : f; }

}  // namespace

BagTransforms::BagTransforms() = default;

void BagTransforms::Read(rosbag::Bag& bag, const std::string& path) {
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static", "tf", "tf_static"}));
  if (view.size() == 0) return;
  // The whole bag's transforms stay: the buffer's cache spans the recording.
  const double span_s = (view.getEndTime() - view.getBeginTime()).toSec();
  Begin(span_s);
  std::vector<std::uint8_t> raw;
  std::vector<geometry_msgs::TransformStamped> transforms;
  for (const rosbag::MessageInstance& m : view) {
    if (m.getDataType() != "tf2_msgs/TFMessage" && m.getDataType() != "tf/tfMessage") continue;
    raw.resize(m.size());
    ros::serialization::OStream stream(raw.data(), static_cast<std::uint32_t>(raw.size()));
    m.write(stream);
    transforms.clear();
    if (!ParseTfMessage(raw.data(), raw.size(), &transforms))
      throw InputError(path + ": a message on '" + m.getTopic() + "' is not a well-formed TFMessage");
    const bool is_static = StripSlash(m.getTopic()) == "tf_static";
    for (geometry_msgs::TransformStamped& t : transforms) {
      t.header.frame_id = StripSlash(t.header.frame_id);
      t.child_frame_id = StripSlash(t.child_frame_id);
      // tf2 refuses (and logs) a non-finite or zero quaternion and a frame named after itself.
      if (buffer_->setTransform(t, "bag", is_static)) parent_[t.child_frame_id] = t.header.frame_id;
    }
  }
}

BagTransforms::~BagTransforms() = default;

void BagTransforms::Begin(double span_s) {
  // ros::Duration holds ±2^31 s; a longer (or corrupt) span keeps everything anyway.
  buffer_ = std::make_unique<tf2::BufferCore>(ros::Duration(std::clamp(span_s, 0.0, 2.0e9) + 10.0));
}

void BagTransforms::Add(const StampedTransform& s, bool is_static) {
  if (!buffer_ || s.nsec >= 1'000'000'000u) return;  // not a time (ros::Time would throw)
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time(s.sec, s.nsec);
  t.header.frame_id = StripSlash(s.parent);
  t.child_frame_id = StripSlash(s.child);
  t.transform.translation.x = s.translation[0];
  t.transform.translation.y = s.translation[1];
  t.transform.translation.z = s.translation[2];
  t.transform.rotation.x = s.rotation_xyzw[0];
  t.transform.rotation.y = s.rotation_xyzw[1];
  t.transform.rotation.z = s.rotation_xyzw[2];
  t.transform.rotation.w = s.rotation_xyzw[3];
  if (buffer_->setTransform(t, "bag", is_static)) parent_[t.child_frame_id] = t.header.frame_id;
}

std::string BagTransforms::RootOf(const std::string& frame) const {
  std::string f = StripSlash(frame);
  for (std::size_t hops = 0; hops <= parent_.size(); ++hops) {  // bounded: a cycle cannot loop
    auto it = parent_.find(f);
    if (it == parent_.end()) return f;
    f = it->second;
  }
  return f;
}

bool BagTransforms::Lookup(const std::string& fixed, const std::string& frame, std::uint32_t sec,
                           std::uint32_t nsec, Eigen::Isometry3d* T) const {
  const std::string target = StripSlash(fixed), source = StripSlash(frame);
  if (target == source) {
    *T = Eigen::Isometry3d::Identity();
    return true;
  }
  if (!buffer_) return false;
  try {
    const geometry_msgs::TransformStamped t = buffer_->lookupTransform(target, source, ros::Time(sec, nsec));
    const auto& q = t.transform.rotation;
    const auto& p = t.transform.translation;
    *T = Eigen::Translation3d(p.x, p.y, p.z) * Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized();
    return true;
  } catch (const std::exception&) {  // tf2::TransformException, or a stamp ros::Time cannot hold
    return false;
  }
}

}  // namespace slipnav::perception::internal
