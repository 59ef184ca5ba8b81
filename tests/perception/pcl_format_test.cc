// The files slipnav writes are the files PCL reads, and the other way round: PCD in its three
// encodings (with and without the per-point friction field) and the labelled PLY, checked with
// PCL's own readers and writers, value for value.

#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

#include "slipnav/perception/cloud.h"

namespace slipnav::perception {
namespace {

namespace fs = std::filesystem;

class PclFormats : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("slipnav_pcl_formats_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // Coordinates of a real scan's magnitude, and a friction field that repeats (compressible).
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-40.0f, 40.0f);
    for (int i = 0; i < 5000; ++i) {
      cloud_.points.emplace_back(u(rng), u(rng), u(rng) / 20.0f);
      cloud_.mu_s.push_back(i % 3 == 0 ? 0.3f : 0.9f);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  Cloud cloud_;
};

TEST_F(PclFormats, PclReadsEveryEncodingSlipnavWrites) {
  for (const std::string enc : {"binary_compressed", "binary", "ascii"}) {
    for (const bool with_mu : {false, true}) {
      SCOPED_TRACE(enc + (with_mu ? " with mu_s" : ""));
      Cloud c = cloud_;
      if (!with_mu) c.mu_s.clear();
      const std::string path = Path("c.pcd");
      WritePcd(path, c, enc);
      pcl::PCLPointCloud2 blob;
      ASSERT_EQ(pcl::io::loadPCDFile(path, blob), 0);
      ASSERT_EQ(blob.width * blob.height, c.points.size());
      ASSERT_EQ(blob.fields.size(), with_mu ? 4u : 3u);
      if (with_mu) EXPECT_EQ(blob.fields[3].name, "mu_s");
      pcl::PointCloud<pcl::PointXYZ> xyz;
      pcl::fromPCLPointCloud2(blob, xyz);
      for (std::size_t i = 0; i < c.points.size(); ++i) {
        ASSERT_EQ(xyz[i].x, c.points[i].x()) << i;  // %.9g in ascii: every float reads back exactly
        ASSERT_EQ(xyz[i].y, c.points[i].y()) << i;
        ASSERT_EQ(xyz[i].z, c.points[i].z()) << i;
      }
      if (with_mu) {
        const std::size_t off = blob.fields[3].offset;
        for (std::size_t i = 0; i < c.points.size(); ++i) {
          float mu;
          std::memcpy(&mu, &blob.data[i * blob.point_step + off], 4);
          ASSERT_EQ(mu, c.mu_s[i]) << i;
        }
      }
    }
  }
}

TEST_F(PclFormats, CompressedOutputIsSmallerThanBinaryOnRepetitiveData) {
  Cloud flat;
  for (int i = 0; i < 20000; ++i) flat.points.emplace_back(static_cast<float>(i % 100) * 0.1f, 0.0f, 0.0f);
  WritePcd(Path("b.pcd"), flat, "binary");
  WritePcd(Path("c.pcd"), flat, "binary_compressed");
  EXPECT_LT(fs::file_size(Path("c.pcd")), fs::file_size(Path("b.pcd")) / 4);
  pcl::PointCloud<pcl::PointXYZ> back;
  ASSERT_EQ(pcl::io::loadPCDFile(Path("c.pcd"), back), 0);
  ASSERT_EQ(back.size(), flat.points.size());
  EXPECT_EQ(back[12345].x, flat.points[12345].x());
}

TEST_F(PclFormats, PclReadsTheLabelledPly) {
  std::vector<std::int32_t> labels(cloud_.points.size());
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = i % 5 == 0 ? -1 : static_cast<std::int32_t>(i % 7);
  WriteLabelledPly(Path("l.ply"), cloud_.points, labels);
  pcl::PointCloud<pcl::PointXYZRGB> back;
  ASSERT_EQ(pcl::PLYReader().read(Path("l.ply"), back), 0);
  ASSERT_EQ(back.size(), cloud_.points.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    ASSERT_EQ(back[i].x, cloud_.points[i].x());
    ASSERT_EQ(back[i].z, cloud_.points[i].z());
    if (labels[i] < 0) {  // unlabelled: grey
      EXPECT_EQ(back[i].r, 128);
      EXPECT_EQ(back[i].g, 128);
      EXPECT_EQ(back[i].b, 128);
    }
  }
  // Points of one label share a colour, points of two neighbouring labels do not.
  EXPECT_EQ(back[1].rgba, back[8].rgba);
  EXPECT_NE(back[1].rgba, back[2].rgba);
}

TEST_F(PclFormats, SlipnavReadsWhatPclWrites) {
  pcl::PointCloud<pcl::PointXYZ> pc;
  for (const auto& p : cloud_.points) pc.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  for (const int mode : {0, 1, 2}) {
    SCOPED_TRACE(mode);
    const std::string path = Path("p.pcd");
    ASSERT_EQ(mode == 0   ? pcl::io::savePCDFileASCII(path, pc)
              : mode == 1 ? pcl::io::savePCDFileBinary(path, pc)
                          : pcl::io::savePCDFileBinaryCompressed(path, pc),
              0);
    const Cloud back = ReadCloud(path);
    ASSERT_EQ(back.points.size(), cloud_.points.size());
    for (std::size_t i = 0; i < back.points.size(); ++i)
      ASSERT_NEAR((back.points[i] - cloud_.points[i]).norm(), 0.0f, mode == 0 ? 1e-4f : 0.0f) << i;
  }
}

}  // namespace
}  // namespace slipnav::perception
