// Fuzz target of the CDR decoders of ROS 2 messages: the first byte chooses the message
// (even: sensor_msgs/msg/PointCloud2 through the public DecodeCdrPointCloud2, odd:
// tf2_msgs/msg/TFMessage), the rest is the message. Any bytes are a cloud that keeps the reader's
// promises or a refusal; never a crash, a read past the message, an
// unbounded allocation or a NaN point.

#include <cmath>
#include <cstdint>
#include <vector>

#include "cdr.h"
#include "fuzz_support.h"
#include "slipnav/perception/cloud.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipnav;
  if (size < 1) return 0;
  const std::uint8_t* msg = data + 1;
  const std::size_t n = size - 1;
  if (data[0] % 2 == 1) {
    std::vector<perception::internal::StampedTransform> transforms;
    if (perception::internal::ParseCdrTfMessage(msg, n, &transforms))
      fuzz::Require(transforms.size() <= n / 72, "no more transforms than the message can hold");
    return 0;
  }
  perception::ReadOptions options;
  options.max_points = 1'000'000;
  perception::ReadReport report;
  try {
    const perception::Cloud cloud =
        perception::DecodeCdrPointCloud2(msg, n, Eigen::Isometry3d::Identity(), options, "fuzz", &report);
    fuzz::Require(!cloud.points.empty(), "a cloud is returned only with points");
    fuzz::Require(cloud.points.size() <= n, "no more points than the message has bytes");
    for (const auto& p : cloud.points) {
      fuzz::Require(p.allFinite(), "points are finite");
      fuzz::Require(p.cwiseAbs().maxCoeff() <= options.max_abs_coordinate_m, "coordinates within the bound");
    }
  } catch (const perception::InputError&) {
    // a clear refusal
  }
  return 0;
}
