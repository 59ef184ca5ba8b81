#pragma once
// The transforms a bag recorded on /tf and /tf_static (tf2_msgs/TFMessage), to bring each cloud
// into one fixed frame at its stamp.

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <Eigen/Geometry>

namespace rosbag {
class Bag;
}
namespace tf2 {
class BufferCore;
}

namespace slipnav::perception::internal {

/// One transform as a bag records it: the pose of `child` in `parent` at a stamp.
struct StampedTransform {
  std::string parent, child;
  std::uint32_t sec{0}, nsec{0};
  double translation[3]{0, 0, 0};
  double rotation_xyzw[4]{0, 0, 0, 1};
};

class BagTransforms {
 public:
  BagTransforms();
  ~BagTransforms();
  /// Reads every TFMessage on /tf and /tf_static of `bag` (decoded with every length checked).
  /// @throws InputError naming `path` for a malformed message.
  void Read(rosbag::Bag& bag, const std::string& path);
  /// Keeps every transform of a recording `span_s` long (the cache spans the whole bag); call once
  /// before Add().
  void Begin(double span_s);
  /// One transform (a ROS 2 bag's, decoded by the caller); frames lose a leading '/'. Transforms tf2
  /// refuses (a non-finite or zero quaternion, a frame its own parent) are dropped.
  void Add(const StampedTransform& t, bool is_static);

  bool empty() const { return parent_.empty(); }
  /// The root of the tree above `frame` (the frame itself when it has no parent).
  std::string RootOf(const std::string& frame) const;
  /// The pose of `frame` in `fixed` at `stamp` [s], interpolated; false when the tree has none
  /// there (frames not connected, or the stamp outside the transforms recorded).
  bool Lookup(const std::string& fixed, const std::string& frame, std::uint32_t sec, std::uint32_t nsec,
              Eigen::Isometry3d* T_fixed_frame) const;

 private:
  std::unique_ptr<tf2::BufferCore> buffer_;
  std::map<std::string, std::string> parent_;  // child → parent, as recorded
};

}  // namespace slipnav::perception::internal
