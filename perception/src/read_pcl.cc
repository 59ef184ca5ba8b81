// PCD and PLY through PCL's readers (every PCD version and encoding PCL reads: ascii, binary,
// binary_compressed, with or without VIEWPOINT).

#include "readers.h"

#include <filesystem>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "point_fields.h"

namespace slipnav::perception::internal {
namespace {

PackedCloud View(const pcl::PCLPointCloud2& c) {
  PackedCloud p;
  p.data = c.data.data();
  p.data_size = c.data.size();
  p.n_points = static_cast<std::size_t>(c.width) * c.height;
  p.point_step = c.point_step;
  p.big_endian = c.is_bigendian;
  for (const auto& f : c.fields) p.fields.push_back({f.name, f.offset, f.datatype, f.count});
  return p;
}

void Decode(const pcl::PCLPointCloud2& c, const ReadOptions& opt, const std::string& path, Cloud* out,
            ReadReport* report) {
  report->organized = c.height > 1;
  AppendPacked(View(c), Eigen::Isometry3d::Identity(), opt.max_abs_coordinate_m, path, out, report);
  RequireSomePoints(*out, *report, path);
}

}  // namespace

void QuietPcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }

Cloud ReadPcd(const std::string& path, const ReadOptions& opt, ReadReport* report) {
  QuietPcl();
  pcl::PCLPointCloud2 c;
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  // The header first, so that a malformed one is told apart from truncated data.
  int data_type = 0;
  unsigned int data_idx = 0;
  if (reader.readHeader(path, c, origin, orientation, version, data_type, data_idx) < 0)
    throw InputError(path + ": not a valid PCD file (malformed or missing header: VERSION, FIELDS, SIZE, TYPE, "
                            "COUNT, WIDTH, HEIGHT, POINTS, DATA)");
  CheckPointBudget(static_cast<std::int64_t>(c.width) * c.height, opt.max_points, path);
  if (reader.read(path, c, origin, orientation, version) < 0)
    throw InputError(path + ": PCD data unreadable (truncated file, or the data does not match the header)");
  Cloud out;
  report->format = "pcd";
  Decode(c, opt, path, &out, report);
  return out;
}

Cloud ReadPly(const std::string& path, const ReadOptions& opt, ReadReport* report) {
  QuietPcl();
  pcl::PCLPointCloud2 c;
  pcl::PLYReader reader;
  if (reader.read(path, c) < 0)
    throw InputError(path + ": not a readable PLY file (malformed header, or truncated data)");
  CheckPointBudget(static_cast<std::int64_t>(c.width) * c.height, opt.max_points, path);
  Cloud out;
  report->format = "ply";
  Decode(c, opt, path, &out, report);
  return out;
}

}  // namespace slipnav::perception::internal
