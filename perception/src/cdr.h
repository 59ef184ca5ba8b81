#pragma once
// ROS 2 messages in CDR (XCDR1, as ROS 2's rmw serialises them), decoded with every length checked
// against what is left of the message: sensor_msgs/msg/PointCloud2 and tf2_msgs/msg/TFMessage.

#include <cstdint>
#include <string>
#include <vector>

#include "bag_tf.h"
#include "slipnav/perception/cloud.h"

namespace slipnav::perception::internal {

/// A sensor_msgs/msg/PointCloud2's header.
struct CdrHeader {
  std::int32_t sec{0};
  std::uint32_t nanosec{0};
  std::string frame_id;
};

/// PointCloud2 in CDR → the plain view (its data pointing into `msg`) and its header; false when a
/// length runs past the message or the encapsulation is not CDR.
bool ParseCdrPointCloud2(const std::uint8_t* msg, std::uint64_t size, PointCloud2View* out, CdrHeader* header);

/// TFMessage in CDR → its transforms (appended); false when malformed.
bool ParseCdrTfMessage(const std::uint8_t* msg, std::uint64_t size, std::vector<StampedTransform>* out);

}  // namespace slipnav::perception::internal
