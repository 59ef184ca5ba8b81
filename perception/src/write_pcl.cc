// PCD and coloured PLY output through PCL's writers.

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "readers.h"
#include "slipnav/common/errors.h"

namespace slipnav::perception {
namespace internal {
void QuietPcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
}  // namespace internal

void WritePcd(const std::string& path, const Cloud& cloud, const std::string& encoding) {
  internal::QuietPcl();
  pcl::PCLPointCloud2 c;
  const bool with_mu = cloud.mu_s.size() == cloud.points.size() && !cloud.mu_s.empty();
  const char* names[4] = {"x", "y", "z", "mu_s"};
  for (std::uint32_t k = 0; k < (with_mu ? 4u : 3u); ++k) {
    pcl::PCLPointField f;
    f.name = names[k];
    f.offset = 4 * k;
    f.datatype = pcl::PCLPointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.height = 1;
  c.width = static_cast<std::uint32_t>(cloud.points.size());
  c.point_step = with_mu ? 16 : 12;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(static_cast<std::size_t>(c.row_step));
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    std::memcpy(&c.data[c.point_step * i], cloud.points[i].data(), 12);
    if (with_mu) std::memcpy(&c.data[c.point_step * i + 12], &cloud.mu_s[i], 4);
  }
  pcl::PCDWriter w;
  int rc;
  if (encoding == "binary_compressed") rc = w.writeBinaryCompressed(path, c);
  else if (encoding == "binary") rc = w.writeBinary(path, c);
  else if (encoding == "ascii") rc = w.writeASCII(path, c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), 8);
  else throw std::invalid_argument("PCD encoding '" + encoding + "': use binary_compressed, binary or ascii");
  if (rc < 0) throw DataError(path + ": cannot write the PCD file");
}

void WriteLabelledPly(const std::string& path, const std::vector<Eigen::Vector3f>& points,
                      const std::vector<std::int32_t>& labels) {
  internal::QuietPcl();
  pcl::PointCloud<pcl::PointXYZRGB> c;
  c.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto& q = c[i];
    q.x = points[i].x();
    q.y = points[i].y();
    q.z = points[i].z();
    const std::int32_t l = i < labels.size() ? labels[i] : -1;
    if (l < 0) {
      q.r = q.g = q.b = 128;
    } else {
      // Golden-angle hues: neighbouring ids get far-apart colours.
      const double h = std::fmod(l * 137.50776405, 360.0) / 60.0;
      const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
      double r = 0, g = 0, b = 0;
      switch (static_cast<int>(h)) {
        case 0: r = 1; g = x; break;
        case 1: r = x; g = 1; break;
        case 2: g = 1; b = x; break;
        case 3: g = x; b = 1; break;
        case 4: r = x; b = 1; break;
        default: r = 1; b = x; break;
      }
      q.r = static_cast<std::uint8_t>(40 + 215 * r);
      q.g = static_cast<std::uint8_t>(40 + 215 * g);
      q.b = static_cast<std::uint8_t>(40 + 215 * b);
    }
  }
  c.width = static_cast<std::uint32_t>(c.size());
  c.height = 1;
  pcl::PLYWriter w;
  if (w.write(path, c, true, false) < 0) throw DataError(path + ": cannot write the PLY file");
}

}  // namespace slipnav::perception
