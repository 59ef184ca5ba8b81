#pragma once
/// @file
/// Point clouds in, point clouds out: the readers (PCD, PLY, whitespace/CSV text, ROS 1 bags) and
/// the writers the tools need (PCD, a PLY coloured by surface, a PointCloud2 bag). Plain data: a
/// cloud is its points and, when the file has one, a per-point static friction field. PCL and the
/// ROS libraries stay in the .cc files.
///
/// Every reader drops invalid returns — any non-finite coordinate, and points at exactly (0, 0, 0),
/// which several sensors write for "no return" — and counts them in the report.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slipnav/common/errors.h"

namespace slipnav::perception {

/// Bad input: the message names the file and what is wrong with it.
using InputError = DataError;

/// A point cloud in the frame it was recorded in [m].
struct Cloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> mu_s;  ///< per-point static friction (a field named mu_s), empty when absent
};

/// What a reader saw.
struct ReadReport {
  std::string format;                 ///< "pcd", "ply", "text", "bag"
  std::int64_t points_in_file{0};     ///< every point, valid or not
  std::int64_t dropped_non_finite{0}; ///< NaN or infinite coordinates
  std::int64_t dropped_zero{0};       ///< exactly (0, 0, 0)
  std::int64_t messages{0};           ///< bag messages read
  bool organized{false};
  std::vector<std::string> fields;    ///< field names in the file
};

/// Options of ReadCloud().
struct ReadOptions {
  std::string format;  ///< "pcd", "ply", "text", "bag", or empty: from the extension
  // ROS bags
  std::string topic;                  ///< the sensor_msgs/PointCloud2 topic (required for a bag)
  int max_messages{0};                ///< 0: every message on the topic
  Eigen::Isometry3d T_fixed{Eigen::Isometry3d::Identity()};  ///< applied to every message's points
  /// Coordinates beyond this magnitude are refused as absurd (a corrupt file or wrong units) [m].
  double max_abs_coordinate_m{1.0e5};
  /// Clouds with more points are refused before they are decoded: the pipeline needs about 120 bytes
  /// a point at its peak (478 MB for 4 M points), so the default, 60 M, bounds it near 7 GB.
  std::int64_t max_points{60'000'000};
};

/// Reads a cloud. @throws InputError naming the file: missing, unreadable, truncated or malformed,
/// unknown format, no x/y/z fields, empty or all-invalid, absurd coordinates, bag without the topic.
Cloud ReadCloud(const std::string& path, const ReadOptions& options = {}, ReadReport* report = nullptr);

/// Writes x y z (and mu_s when present) as a PCD: "binary_compressed" (default), "binary" or "ascii".
void WritePcd(const std::string& path, const Cloud& cloud, const std::string& encoding = "binary_compressed");

/// Writes a binary PLY with a colour per point: labels ≥ 0 get a distinct colour each, −1 grey.
void WriteLabelledPly(const std::string& path, const std::vector<Eigen::Vector3f>& points,
                      const std::vector<std::int32_t>& labels);

/// Writes a ROS 1 bag with one sensor_msgs/PointCloud2 message (x y z float32) per cloud on `topic`,
/// stamped 1 s apart, in frame `frame_id`.
void WritePointCloud2Bag(const std::string& path, const std::string& topic, const std::vector<Cloud>& clouds,
                         const std::string& frame_id = "sensor");

}  // namespace slipnav::perception
