// sensor_msgs/PointCloud2 as plain data → a cloud, every length checked before it is used.

#include <string>

#include "big_vector.h"
#include "point_fields.h"
#include "slipnav/perception/cloud.h"

namespace slipnav::perception {

namespace internal {

void AppendPointCloud2(const PointCloud2View& msg, const Eigen::Isometry3d& T, const ReadOptions& options,
                       const std::string& source, Cloud* out, ReadReport* report) {
  ReadReport& r = *report;
  if (msg.is_bigendian)
    throw InputError(source + ": big-endian PointCloud2 data (is_bigendian = true) is not read: convert it first");
  const std::uint64_t n = static_cast<std::uint64_t>(msg.width) * msg.height;
  CheckPointBudget(static_cast<std::int64_t>(n), options.max_points, source);
  if (n == 0) throw InputError(source + ": the cloud is empty (width x height = 0)");
  if (msg.point_step == 0) throw InputError(source + ": point_step = 0");
  const std::uint64_t row_bytes = static_cast<std::uint64_t>(msg.width) * msg.point_step;
  if (msg.row_step < row_bytes)
    throw InputError(source + ": row_step = " + std::to_string(msg.row_step) + " is less than width x point_step = " +
                     std::to_string(row_bytes));
  if (static_cast<std::uint64_t>(msg.row_step) * (msg.height - 1) + row_bytes > msg.data_size)
    throw InputError(source + ": " + std::to_string(msg.height) + " rows of row_step " + std::to_string(msg.row_step) +
                     " bytes need more than the data's " + std::to_string(msg.data_size) + " bytes");
  PackedCloud pc;
  pc.point_step = msg.point_step;
  for (const auto& f : msg.fields) pc.fields.push_back({f.name, f.offset, f.datatype, f.count});
  ReserveOnHugePages(&out->points, out->points.size() + static_cast<std::size_t>(n));  // once: rows append into it
  // Contiguous rows are one block of records; rows that end in padding (row_step > width·point_step)
  // are decoded row by row.
  const bool contiguous = msg.row_step == row_bytes;
  const std::uint32_t blocks = contiguous ? 1 : msg.height;
  pc.n_points = contiguous ? static_cast<std::size_t>(n) : msg.width;
  for (std::uint32_t row = 0; row < blocks; ++row) {
    pc.data = msg.data + static_cast<std::size_t>(row) * msg.row_step;
    pc.data_size = static_cast<std::size_t>(pc.n_points * msg.point_step);
    r.fields.clear();
    AppendPacked(pc, T, options, source, out, &r);
  }
}

}  // namespace internal

Cloud DecodePointCloud2(const PointCloud2View& msg, const Eigen::Isometry3d& T, const ReadOptions& options,
                        const std::string& source, ReadReport* report) {
  ReadReport local;
  ReadReport& r = report ? *report : local;
  r.format = "PointCloud2";
  r.organized = msg.height > 1;
  Cloud out;
  internal::AppendPointCloud2(msg, T, options, source, &out, &r);
  internal::RequireSomePoints(out, r, source);
  out.origin_m = r.origin_m;
  out.sensor_m = T.translation() - r.origin_m;
  return out;
}

}  // namespace slipnav::perception
