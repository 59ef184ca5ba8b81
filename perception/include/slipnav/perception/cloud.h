#pragma once
/// @file
/// Point clouds in, point clouds out: the readers (PCD, PLY, whitespace/CSV text, ROS 1 and ROS 2 bags) and
/// the writers the tools need (PCD, a PLY coloured by surface, a PointCloud2 bag). Plain data: a
/// cloud is its points and, when the file has one, a per-point static friction field. PCL and the
/// ROS libraries stay in the .cc files.
///
/// Every reader drops invalid returns — any non-finite coordinate, and points at exactly (0, 0, 0),
/// which several sensors write for "no return" — and counts them in the report.

#include <cstdint>
#include <limits>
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
  /// Per point, the beam of a spinning LiDAR that returned it (a field named `ring`, as Velodyne's
  /// and Ouster's drivers write it), empty when absent: what a user needs to thin a scan to fewer
  /// beams, or to tell its rings apart.
  std::vector<std::uint16_t> ring;
  /// The shift the reader subtracted from the file's coordinates (ReadOptions::origin) [m]; the
  /// terrain map made from the cloud keeps it as its frame_origin_m.
  Eigen::Vector3d origin_m{Eigen::Vector3d::Zero()};
  /// Where the sensor stood, in the cloud's frame (after the reader's shift) [m]: a single scan's
  /// rays start here (the ring gaps of PerceptionConfig::scan_gap_*). The readers give a bag's
  /// last cloud's sensor (its transform's origin); a file's is zero, the origin of the frame its
  /// points come out in (the sensor's frame of a scan recorded in it).
  Eigen::Vector3d sensor_m{Eigen::Vector3d::Zero()};
};

/// What a reader saw.
struct ReadReport {
  std::string format;                 ///< "pcd", "ply", "text", "bag", "mcap", "sqlite3"
  std::int64_t points_in_file{0};     ///< every point, valid or not
  std::int64_t dropped_non_finite{0}; ///< NaN or infinite coordinates
  std::int64_t dropped_zero{0};       ///< exactly (0, 0, 0)
  std::int64_t messages{0};           ///< bag messages read
  std::int64_t messages_in_topic{0};  ///< bag messages on the topic
  std::string fixed_frame;            ///< the frame the bag's TF brought the clouds into (empty: no TF)
  std::int64_t skipped_no_transform{0};  ///< bag clouds without a transform to fixed_frame at their stamp
  /// A ROS 2 bag's own index located its messages (an MCAP summary with chunk indexes, SQLite's
  /// table); false: every record of the file was scanned.
  bool used_index{false};
  bool organized{false};
  std::vector<std::string> fields;    ///< field names in the file
  /// The shift subtracted from every point (after the units and T_fixed), in metres: zero unless
  /// ReadOptions::origin asked for one or chose one.
  Eigen::Vector3d origin_m{Eigen::Vector3d::Zero()};
  /// The points' extent in the frame they are returned in (the shifted frame) [m].
  Eigen::AlignedBox3d extent_m;
  std::vector<std::string> warnings;  ///< what was read but not as recorded (a bag cut off mid-record)
};

/// How a reader shifts a cloud's frame before its coordinates become float (a float holds about 7
/// digits: a millimetre at 10 km, 6 cm at a UTM northing of 5·10^6 m).
enum class OriginMode {
  kAuto,   ///< shift only when the first valid point lies beyond ReadOptions::float_safe_m (and
           ///< within 10^8 m, the reach of coordinates on Earth): by that point rounded to the kilometre
  kGiven,  ///< shift by ReadOptions::origin_m
  kNone,   ///< never shift
};

/// Options of ReadCloud().
struct ReadOptions {
  /// "pcd", "ply", "text", "bag" (ROS 1), "mcap" or "sqlite3" (a ROS 2 bag's storage file), or
  /// empty: from the extension (a folder with a metadata.yaml is a ROS 2 bag)
  std::string format;
  // ROS bags
  std::string topic;                  ///< the sensor_msgs/PointCloud2 topic (required for a bag)
  int max_messages{0};                ///< 0: every message on the topic
  /// The part of the recording read: messages recorded from start_s to end_s seconds after the bag's
  /// first message (by the time the recorder received them, as `rosbag play --start` and
  /// `ros2 bag play --start-offset` count it).
  double start_s{0.0};
  double end_s{std::numeric_limits<double>::infinity()};
  Eigen::Isometry3d T_fixed{Eigen::Isometry3d::Identity()};  ///< applied to every message's points
  /// Where the bag has /tf or /tf_static: each cloud is brought into `fixed_frame` (empty: the root
  /// of the TF tree above the first cloud's frame) at its stamp, interpolated, before T_fixed; a
  /// cloud with no transform there is skipped and counted. false: the clouds as recorded.
  bool use_tf{true};
  std::string fixed_frame;
  /// Metres per unit of the file's coordinates (0.001 for millimetres), applied to every point first.
  double metres_per_unit{1.0};
  OriginMode origin{OriginMode::kAuto};
  Eigen::Vector3d origin_m{Eigen::Vector3d::Zero()};  ///< with OriginMode::kGiven [m]
  double float_safe_m{1.0e4};  ///< OriginMode::kAuto shifts a cloud with a coordinate beyond this [m]
  /// Coordinates (after the shift) beyond this magnitude are refused as absurd (a corrupt file or
  /// wrong units) [m].
  double max_abs_coordinate_m{1.0e5};
  /// Clouds with more points are refused before they are decoded: the pipeline needs about 120 bytes
  /// a point at its peak (478 MB for 4 M points), so the default, 60 M, bounds it near 7 GB.
  std::int64_t max_points{60'000'000};
};

/// Reads a cloud. @throws InputError naming the file: missing, unreadable, truncated or malformed,
/// unknown format, no x/y/z fields, empty or all-invalid, absurd coordinates, bag without the topic.
Cloud ReadCloud(const std::string& path, const ReadOptions& options = {}, ReadReport* report = nullptr);

/// A sensor_msgs/PointCloud2 as plain data (no ROS type): the layout of its packed records and its
/// bytes. Datatypes as sensor_msgs numbers them: 1 INT8, 2 UINT8, 3 INT16, 4 UINT16, 5 INT32,
/// 6 UINT32, 7 FLOAT32, 8 FLOAT64.
struct PointCloud2View {
  struct Field {
    std::string name;
    std::uint32_t offset{0};
    std::uint8_t datatype{0};
    std::uint32_t count{1};
  };
  std::uint32_t height{1}, width{0}, point_step{0}, row_step{0};
  bool is_bigendian{false};
  std::vector<Field> fields;
  const std::uint8_t* data{nullptr};
  std::size_t data_size{0};
};

/// The valid points of a PointCloud2 (any numeric x, y, z, extra fields and padding; organized or
/// not; rows of row_step bytes), transformed by `T` into the frame the caller wants. NaN and
/// (0, 0, 0) returns are dropped and counted in `report`. @throws InputError naming `source` and
/// the problem: big-endian data, no x, y or z, point_step or row_step that disagree with each other
/// or with the data's size, width·height beyond the data, more points than options.max_points, or no
/// valid point at all.
Cloud DecodePointCloud2(const PointCloud2View& msg, const Eigen::Isometry3d& T, const ReadOptions& options,
                        const std::string& source, ReadReport* report = nullptr);

/// A sensor_msgs/msg/PointCloud2 serialised in CDR, as ROS 2 sends and records it (the bytes of an
/// rclcpp::SerializedMessage, either byte order), decoded and checked as DecodePointCloud2() does.
/// @throws InputError naming `source` also when a length runs past the message.
Cloud DecodeCdrPointCloud2(const std::uint8_t* data, std::size_t size, const Eigen::Isometry3d& T,
                           const ReadOptions& options, const std::string& source, ReadReport* report = nullptr);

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
