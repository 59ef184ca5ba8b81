#pragma once
// Packed point records (PCL's PCLPointCloud2, ROS's PointCloud2): one decoder for both.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "slipnav/perception/cloud.h"

namespace slipnav::perception::internal {

/// A field of a packed point record. Datatypes as PCL and sensor_msgs number them:
/// 1 INT8, 2 UINT8, 3 INT16, 4 UINT16, 5 INT32, 6 UINT32, 7 FLOAT32, 8 FLOAT64.
struct PackedField {
  std::string name;
  std::uint32_t offset{0};
  std::uint8_t datatype{0};
  std::uint32_t count{1};
};

struct PackedCloud {
  const std::uint8_t* data{nullptr};
  std::size_t data_size{0};
  std::size_t n_points{0};
  std::size_t point_step{0};
  bool big_endian{false};
  /// false: records of point_step bytes, field at `offset` in each (PCL, PointCloud2). true: struct
  /// of arrays (binary_compressed PCD): field k of point i at n_points·offset_k + i·size_k·count_k.
  bool columnar{false};
  std::vector<PackedField> fields;
};

/// Bytes of one value of a datatype (1 INT8 … 8 FLOAT64); 0 if unknown.
std::size_t SizeOf(std::uint8_t datatype);
/// One value of a datatype at `p`, byte-swapped when big-endian.
double DecodeValue(const std::uint8_t* p, std::uint8_t datatype, bool big_endian);
/// The words of a header or data line, split at spaces, tabs and carriage returns.
std::vector<std::string_view> Words(std::string_view line);
/// A number as from_chars reads it, or nan / inf in any case (with a sign): true on success.
bool ParseNumber(std::string_view word, double* value);

/// Appends the valid points of `in` (transformed by T) to `out`, counting dropped ones in `report`.
/// @throws InputError naming `source` when x, y or z is missing or of a non-numeric type, when the
/// record size does not fit the data, or for a coordinate beyond `max_abs`.
void AppendPacked(const PackedCloud& in, const Eigen::Isometry3d& T, const ReadOptions& options,
                  const std::string& source, Cloud* out, ReadReport* report);

/// Refuses a cloud that would hold more than `max_points` points. @throws InputError naming `source`.
void CheckPointBudget(std::int64_t points, std::int64_t max_points, const std::string& source);

/// A bag's topic: its message type and how many messages it has.
struct TopicSummary {
  std::string topic, type;
  std::int64_t messages{0};
};
/// "the bag's PointCloud2 topics: /points (263 messages), ..." (those of `cloud_type`) or, where the
/// bag has none, every topic with its type: what a user is told on a missing or wrong topic.
std::string DescribeBagTopics(const std::vector<TopicSummary>& topics, std::string_view cloud_type);

/// A cloud whose XY extent passes this is likely not in metres (a terrain scan spans metres to a few
/// kilometres; a thousand times that is a cloud in millimetres) [m].
constexpr double kMillimetreCloudSpan_m = 5.0e3;

/// After all input: throws InputError naming `source` when no valid point is left.
void RequireSomePoints(const Cloud& cloud, const ReadReport& report, const std::string& source);

/// After a bag (ROS 1 or 2): RequireSomePoints(), and first, where the bag's TF left no cloud, an
/// InputError saying so and what to do.
void RequireSomeBagPoints(const Cloud& cloud, const ReadReport& report, const ReadOptions& options,
                          const std::string& path);

/// A bag's window of time (ReadOptions::start_s, end_s) without a message on the topic, in a
/// recording of `span_s` seconds. @throws InputError naming `path`.
[[noreturn]] void ThrowEmptyWindow(const std::string& path, const ReadOptions& options, double span_s);

/// Appends the valid points of a PointCloud2 (rows of row_step bytes, padding skipped), checked as
/// DecodePointCloud2() documents, to `out`.
void AppendPointCloud2(const PointCloud2View& msg, const Eigen::Isometry3d& T, const ReadOptions& options,
                       const std::string& source, Cloud* out, ReadReport* report);

/// Keeps only the finite, nonzero points (dropping and counting the others); brings a kept one into
/// the frame it is returned in — units, then `T` (null: none), then the origin shift (chosen at the cloud's first
/// kept point, `first`, under OriginMode::kAuto) — and checks its magnitude there.
bool ConditionPoint(Eigen::Vector3d* p, const Eigen::Isometry3d* T, const ReadOptions& options, bool first,
                    const std::string& source, ReadReport* report);

}  // namespace slipnav::perception::internal
