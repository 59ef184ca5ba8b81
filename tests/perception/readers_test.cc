// Readers and writers: every format gives back the same points; invalid returns are dropped and
// counted; a ROS bag of PointCloud2 messages gives the same terrain map as the PCD; every kind of
// bad input gets an InputError that names the file.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "slipnav/maps/io/occupancy.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/perception/pipeline.h"

namespace slipnav::perception {
namespace {

namespace fs = std::filesystem;

class Readers : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("slipnav_readers_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const maps::GeneratedScene s = maps::MakeGeneratedScene("tab4-a");
    maps::LidarModel sparse = s.lidar;
    sparse.azimuth_step_rad *= 2.0;
    cloud_.points = maps::SampleLidar(s.truth, s.sensors, sparse, 3).points_W;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void WriteText(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
  }
  // Expects ReadCloud(path) to throw an InputError whose message names the file and contains `what`.
  void ExpectBad(const std::string& path, const std::string& what, const ReadOptions& o = {}) const {
    try {
      ReadCloud(path, o);
      ADD_FAILURE() << path << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
  }
  fs::path dir_;
  Cloud cloud_;
};

TEST_F(Readers, EveryPcdEncodingPlyAndTextGiveTheSamePoints) {
  for (const std::string enc : {"binary_compressed", "binary", "ascii"}) {
    SCOPED_TRACE(enc);
    WritePcd(Path("c.pcd"), cloud_, enc);
    ReadReport rr;
    const Cloud back = ReadCloud(Path("c.pcd"), {}, &rr);
    ASSERT_EQ(back.points.size(), cloud_.points.size());
    EXPECT_EQ(rr.format, "pcd");
    double worst = 0.0;
    for (std::size_t i = 0; i < back.points.size(); ++i)
      worst = std::max(worst, static_cast<double>((back.points[i] - cloud_.points[i]).norm()));
    EXPECT_LE(worst, enc == "ascii" ? 1e-5 : 0.0);
  }
  WriteLabelledPly(Path("c.ply"), cloud_.points, std::vector<std::int32_t>(cloud_.points.size(), 1));
  const Cloud ply = ReadCloud(Path("c.ply"));
  ASSERT_EQ(ply.points.size(), cloud_.points.size());
  EXPECT_EQ(ply.points[17], cloud_.points[17]);
  std::ostringstream txt;
  txt.precision(9);
  txt << "# x y z, comma separated\nx,y,z\n";
  for (const auto& p : cloud_.points) txt << p.x() << "," << p.y() << "," << p.z() << "\n";
  WriteText("c.csv", txt.str());
  const Cloud text = ReadCloud(Path("c.csv"));
  ASSERT_EQ(text.points.size(), cloud_.points.size());
  EXPECT_EQ(text.points.back(), cloud_.points.back());
}

TEST_F(Readers, OldPcdWithoutViewpointNaNsAndZerosAreDroppedAndCounted) {
  // VERSION .7 and no VIEWPOINT line, as in the plane_seg files; an extra F8 field and a U1 one.
  WriteText("old.pcd",
            "# .PCD v.7 - Point Cloud Data file format\nVERSION .7\nFIELDS x y z timestamp ring\n"
            "SIZE 4 4 4 8 1\nTYPE F F F F U\nCOUNT 1 1 1 1 1\nWIDTH 5\nHEIGHT 1\nPOINTS 5\nDATA ascii\n"
            "1 2 3 0.5 1\nnan nan nan 0.6 2\n0 0 0 0.7 3\n4 5 6 0.8 4\n-1 -2 -3 0.9 5\n");
  ReadReport rr;
  const Cloud c = ReadCloud(Path("old.pcd"), {}, &rr);
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(rr.points_in_file, 5);
  EXPECT_EQ(rr.dropped_non_finite, 1);
  EXPECT_EQ(rr.dropped_zero, 1);
  // The beam of each point kept, from its ring field; a ring that is no beam index is refused.
  EXPECT_EQ(c.ring, (std::vector<std::uint16_t>{1, 4, 5}));
  WriteText("bad_ring.pcd",
            "VERSION .7\nFIELDS x y z ring\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
            "POINTS 2\nDATA ascii\n1 2 3 7\n4 5 6 1.5\n");
  ExpectBad(Path("bad_ring.pcd"), "field 'ring' of point 1 is 1.5");
  WriteText("no_ring.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                           "POINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_TRUE(ReadCloud(Path("no_ring.pcd")).ring.empty());
}

TEST_F(Readers, RosBagRoundTripGivesTheSameTerrainMapAsThePcd) {
  // Three messages (the cloud split in thirds) on /points, read back and accumulated.
  std::vector<Cloud> parts(3);
  for (std::size_t i = 0; i < cloud_.points.size(); ++i) parts[3 * i / cloud_.points.size()].points.push_back(cloud_.points[i]);
  WritePointCloud2Bag(Path("scan.bag"), "/points", parts);
  ReadOptions o;
  o.topic = "/points";
  ReadReport rr;
  const Cloud from_bag = ReadCloud(Path("scan.bag"), o, &rr);
  EXPECT_EQ(rr.messages, 3);
  ASSERT_EQ(from_bag.points.size(), cloud_.points.size());
  WritePcd(Path("scan.pcd"), cloud_);
  const Cloud from_pcd = ReadCloud(Path("scan.pcd"));
  const std::string a = maps::io::TerrainMapToJson(SegmentCloud(from_bag, {}).map);
  const std::string b = maps::io::TerrainMapToJson(SegmentCloud(from_pcd, {}).map);
  EXPECT_EQ(a, b);
  EXPECT_GE(SegmentCloud(from_bag, {}).map.surfaces().size(), 2u);
  // One message only, under a fixed transform (sensor 1 m up, yawed 90°).
  o.max_messages = 1;
  o.T_fixed = Eigen::Translation3d(0.0, 0.0, 1.0) * Eigen::AngleAxisd(slip::kPi / 2, Eigen::Vector3d::UnitZ());
  const Cloud one = ReadCloud(Path("scan.bag"), o, &rr);
  ASSERT_EQ(one.points.size(), parts[0].points.size());
  const Eigen::Vector3f p = parts[0].points[5];
  EXPECT_NEAR((one.points[5] - Eigen::Vector3f(-p.y(), p.x(), p.z() + 1.0f)).norm(), 0.0f, 1e-5f);
}

TEST_F(Readers, PerPointFrictionFieldAndFrictionLabels) {
  // mu_s = 0.3 on the points of the far half (x > 0), 0.9 on the near half.
  Cloud c = cloud_;
  for (const auto& p : c.points) c.mu_s.push_back(p.x() > 0.0f ? 0.3f : 0.9f);
  WritePcd(Path("mu.pcd"), c);
  const Cloud back = ReadCloud(Path("mu.pcd"));
  ASSERT_EQ(back.mu_s.size(), back.points.size());
  const SegmentResult r = SegmentCloud(back, {});
  const maps::SurfaceId far = r.map.SurfaceAt(2.0, 0.0), near = r.map.SurfaceAt(-2.0, 0.0);
  ASSERT_GE(far, 0);
  ASSERT_GE(near, 0);
  EXPECT_NEAR(r.map.surfaces()[far].mu_s, 0.3, 0.02);
  EXPECT_NEAR(r.map.surfaces()[near].mu_s, 0.9, 0.02);
  // A labels file overrides per region (by the surface's centroid).
  WriteText("labels.json", R"({"format": "slipnav-friction/1", "default_mu_s": 0.5,
      "regions": [{"name": "ice", "mu_s": 0.1, "polygon_m": [[0, -5], [5, -5], [5, 5], [0, 5]]}]})");
  PerceptionConfig pc;
  const maps::FrictionLabels labels = maps::io::LoadFrictionLabels(Path("labels.json"));
  pc.default_mu_s = labels.default_mu_s;
  pc.friction_regions = labels.regions;
  const SegmentResult l = SegmentCloud(cloud_, pc);
  EXPECT_DOUBLE_EQ(l.map.surfaces()[l.map.SurfaceAt(2.0, 0.0)].mu_s, 0.1);
  EXPECT_DOUBLE_EQ(l.map.surfaces()[l.map.SurfaceAt(-2.0, 0.0)].mu_s, 0.5);
}

TEST_F(Readers, OctoMapHoldsTheOccupiedCells) {
  const std::vector<Eigen::Vector3d> occ = {{1.0, 1.0, 0.5}, {1.02, 1.01, 0.51}, {-2.0, 0.5, 1.2}};
  maps::io::WriteOccupancyBt(Path("o.bt"), {0.1, occ});
  const maps::OccupancyMap read = maps::io::ReadOccupancyBt(Path("o.bt"));
  const std::vector<Eigen::Vector3d>& back = read.occupied_W;
  EXPECT_DOUBLE_EQ(read.resolution_m, 0.1);
  ASSERT_EQ(back.size(), 2u);  // the first two share a cell
  for (const auto& p : occ) {
    bool covered = false;
    for (const auto& q : back) covered = covered || ((p - q).cwiseAbs().maxCoeff() <= 0.05 + 1e-6);
    EXPECT_TRUE(covered) << p.transpose();
  }
}

// A PointCloud2 as plain data: organized rows with padding, float64 x/y/z among other fields,
// NaN and zero returns dropped, a transform applied; every inconsistent layout refused by name.
TEST(PointCloud2, OrganizedPaddedFloat64AndBadLayouts) {
  // 2 rows of 3 points; a record: intensity (float32) then x, y, z (float64) = 28 bytes; rows of 96.
  PointCloud2View v;
  v.height = 2;
  v.width = 3;
  v.point_step = 28;
  v.row_step = 96;
  v.fields = {{"intensity", 0, 7, 1}, {"x", 4, 8, 1}, {"y", 12, 8, 1}, {"z", 20, 8, 1}};
  std::vector<std::uint8_t> data(2 * 96, 0xAB);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double pts[6][3] = {{1, 2, 3}, {4, 5, 6}, {nan, 0, 0}, {0, 0, 0}, {7, 8, 9}, {-1, -2, -3}};
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c)
      std::memcpy(&data[static_cast<size_t>(r * 96 + c * 28 + 4)], pts[r * 3 + c], 24);
  v.data = data.data();
  v.data_size = data.size();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(10, 0, 0);
  ReadReport report;
  const Cloud c = DecodePointCloud2(v, T, {}, "msg", &report);
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(11, 2, 3));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(14, 5, 6));
  EXPECT_EQ(c.points[2], Eigen::Vector3f(17, 8, 9));
  EXPECT_EQ(c.points[3], Eigen::Vector3f(9, -2, -3));
  EXPECT_EQ(c.sensor_m, Eigen::Vector3d(10, 0, 0));  // the message frame's origin: where its rays start
  EXPECT_EQ(report.dropped_non_finite, 1);
  EXPECT_EQ(report.dropped_zero, 1);
  EXPECT_TRUE(report.organized);
  auto refused = [&](PointCloud2View bad, const std::string& needle) {
    try {
      DecodePointCloud2(bad, T, {}, "msg");
      ADD_FAILURE() << "accepted: expected '" << needle << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  PointCloud2View b = v;
  b.is_bigendian = true;
  refused(b, "big-endian");
  b = v;
  b.row_step = 80;
  refused(b, "row_step = 80 is less than width x point_step = 84");
  b = v;
  b.height = 3;
  refused(b, "3 rows of row_step 96 bytes need more than the data's 192 bytes");
  b = v;
  b.fields.pop_back();
  refused(b, "no 'z' field");
  b = v;
  b.point_step = 20;
  b.row_step = 96;
  refused(b, "field 'z' lies outside the point record");
  b = v;
  b.width = 0;
  refused(b, "empty");
  ReadOptions few;
  few.max_points = 5;
  try {
    DecodePointCloud2(v, T, few, "msg");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("6 points: above the limit of 5"), std::string::npos) << e.what();
  }
}

TEST_F(Readers, BadInputsNameTheFileAndTheProblem) {
  ExpectBad(Path("missing.pcd"), "no such file");
  WriteText("empty.pcd", "");
  ExpectBad(Path("empty.pcd"), "empty");
  WriteText("cloud.las", "LASF");
  ExpectBad(Path("cloud.las"), "unknown cloud format");
  ExpectBad(dir_.string(), "directory");
  WriteText("header.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4\nGARBAGE\n");
  ExpectBad(Path("header.pcd"), "PCD");
  // A binary PCD cut in the middle of its data.
  WritePcd(Path("full.pcd"), cloud_, "binary");
  const auto size = fs::file_size(Path("full.pcd"));
  fs::copy_file(Path("full.pcd"), Path("cut.pcd"));
  fs::resize_file(Path("cut.pcd"), size / 2);
  ExpectBad(Path("cut.pcd"), "PCD");
  WritePcd(Path("fullc.pcd"), cloud_, "binary_compressed");
  fs::copy_file(Path("fullc.pcd"), Path("cutc.pcd"));
  fs::resize_file(Path("cutc.pcd"), fs::file_size(Path("fullc.pcd")) / 2);
  ExpectBad(Path("cutc.pcd"), "PCD");
  WriteText("noz.pcd", "VERSION .7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n");
  ExpectBad(Path("noz.pcd"), "no 'z' field");
  WriteText("zeros.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n"
                         "DATA ascii\n0 0 0\nnan nan nan\n");
  ExpectBad(Path("zeros.pcd"), "all 2 points are invalid");
  WriteText("far.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n"
                       "DATA ascii\n1e9 0 0\n");
  ExpectBad(Path("far.pcd"), "absurd coordinate");
  ReadOptions small;
  small.max_points = 1000;
  WriteLabelledPly(Path("c.ply"), cloud_.points, {});
  {
    std::ofstream t(Path("big.txt"));
    for (int i = 0; i < 1500; ++i) t << i << " 1 2\n";
  }
  small.topic = "/points";
  ExpectBad(Path("big.txt"), "above the limit of 1000", small);
  WriteText("bad.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nend_header\n\x01\x02");
  ExpectBad(Path("bad.ply"), "");
  WriteText("short.txt", "1 2\n3 4\n");
  ExpectBad(Path("short.txt"), "at least 3 columns");
  WriteText("ragged.txt", "1 2 3\n4 5 6 7\n");
  ExpectBad(Path("ragged.txt"), "columns");
  WriteText("words.txt", "1 2 3\n4 five 6\n");
  ExpectBad(Path("words.txt"), "not a number");
  WriteText("noxyz.txt", "a b c\n1 2 3\n");
  ExpectBad(Path("noxyz.txt"), "no x, y and z");
  // A cloud above the point budget is refused before it is decoded, in every format.
  ExpectBad(Path("full.pcd"), "above the limit of 1000", small);
  ExpectBad(Path("c.ply"), "above the limit of 1000", small);
  WritePointCloud2Bag(Path("b.bag"), "/points", {cloud_});
  ReadOptions o;
  ExpectBad(Path("b.bag"), "needs a topic (--topic NAME); the bag's PointCloud2 topics: /points (1 message)", o);
  ExpectBad(Path("b.bag"), "above the limit of 1000", small);
  o.topic = "/velodyne_points";
  ExpectBad(Path("b.bag"), "no messages on topic '/velodyne_points'; the bag's PointCloud2 topics: /points (1 message)", o);
  WriteText("junk.bag", "#ROSBAG V2.0\nthis is not a bag");
  o.topic = "/points";
  ExpectBad(Path("junk.bag"), "bag", o);
}

// A window of recording time: rosbag records the messages at 1, 2, 3 and 4 s; the window counts
// from the first of them.
TEST_F(Readers, RosBagWindowOfRecordingTimePicksItsMessages) {
  std::vector<Cloud> parts(4);
  for (std::size_t i = 0; i < 40; ++i) parts[i / 10].points.push_back(cloud_.points[i]);
  WritePointCloud2Bag(Path("drive.bag"), "/points", parts);
  ReadOptions o;
  o.topic = "/points";
  o.start_s = 1.0;
  o.end_s = 2.0;
  ReadReport rr;
  const Cloud middle = ReadCloud(Path("drive.bag"), o, &rr);
  EXPECT_EQ(rr.messages, 2);
  EXPECT_EQ(rr.messages_in_topic, 2);
  ASSERT_EQ(middle.points.size(), 20u);
  EXPECT_EQ(middle.points.front(), parts[1].points.front());
  EXPECT_EQ(middle.points.back(), parts[2].points.back());
  o.start_s = 3.5;
  o.end_s = std::numeric_limits<double>::infinity();
  ExpectBad(Path("drive.bag"), "no messages on topic '/points' from 3.5 s to inf s (--start, --end): the recording spans 3.000 s", o);
  o.start_s = 2.0;
  o.end_s = 1.0;
  EXPECT_THROW(ReadCloud(Path("drive.bag"), o), std::invalid_argument);
}

// PLY written by hand: the three encodings, any numeric type, elements before the vertices and
// list properties are read to the same values; a PCD with COUNT > 1 and integer fields too.
TEST_F(Readers, PlyEncodingsTypesAndListsAndPcdCountsGiveTheWrittenValues) {
  WriteText("a.ply", "ply\nformat ascii 1.0\ncomment by hand\nelement face 1\nproperty list uchar int vertex_indices\n"
                     "element vertex 2\nproperty double x\nproperty short y\nproperty list uchar float extra\n"
                     "property float z\nproperty float mu_s\nend_header\n3 0 1 1\n1.5 -2 2 7 8 0.25 0.5\n3 4 0 5 0.6\n");
  const Cloud a = ReadCloud(Path("a.ply"));
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_EQ(a.points[0], Eigen::Vector3f(1.5f, -2.0f, 0.25f));
  EXPECT_EQ(a.points[1], Eigen::Vector3f(3.0f, 4.0f, 5.0f));
  ASSERT_EQ(a.mu_s.size(), 2u);
  EXPECT_FLOAT_EQ(a.mu_s[0], 0.5f);
  EXPECT_FLOAT_EQ(a.mu_s[1], 0.6f);
  // Big-endian binary: x = 1.0f (3f 80 00 00), y = −1 as int32, z = 2.0 as double.
  std::string be = "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nproperty int y\n"
                   "property double z\nend_header\n";
  be += std::string("\x3f\x80\x00\x00", 4) + std::string("\xff\xff\xff\xff", 4) + std::string("\x40\x00\0\0\0\0\0\0", 8);
  WriteText("be.ply", be);
  const Cloud b = ReadCloud(Path("be.ply"));
  ASSERT_EQ(b.points.size(), 1u);
  EXPECT_EQ(b.points[0], Eigen::Vector3f(1.0f, -1.0f, 2.0f));
  // PCD: x with COUNT 2 (the first value is the coordinate), integer y, uint8 z.
  WriteText("count.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 2 1\nTYPE F I U\nCOUNT 2 1 1\nWIDTH 2\nHEIGHT 1\n"
                         "POINTS 2\nDATA ascii\n0.5 9 -3 7\n1.25 9 4 200\n");
  const Cloud c = ReadCloud(Path("count.pcd"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(0.5f, -3.0f, 7.0f));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(1.25f, 4.0f, 200.0f));
}

// What fuzzing found (fuzz/corpus/*/found_*): each is refused with a message, never a crash.
TEST_F(Readers, MalformedHeadersAndLengthsFoundByFuzzingAreRefused) {
  WriteText("nofields.pcd", "VERSION .7\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  ExpectBad(Path("nofields.pcd"), "malformed PCD header: no FIELDS");
  WriteText("disagree.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  ExpectBad(Path("disagree.pcd"), "must name as many fields");
  WriteText("nul.pcd", std::string("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\0\0\nPOINTS 1\nDATA ascii\n1 2 3\n", 71));
  ExpectBad(Path("nul.pcd"), "NUL byte");
  WriteText("lie.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 50000000\nPOINTS 50000000\nDATA binary\n0123");
  ExpectBad(Path("lie.pcd"), "truncated PCD");
  WriteText("lzf.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA binary_compressed\n" +
                           std::string("\x04\0\0\0\x0c\0\0\0\xe0\xff\xff\xff", 12));
  ExpectBad(Path("lzf.pcd"), "does not decompress");
  WriteText("nan_mu.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nproperty float mu_s\nend_header\n1 2 3 nan\n");
  ExpectBad(Path("nan_mu.ply"), "field 'mu_s' of point 0 is nan");
  WriteText("list.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty list uint float q\n"
                        "property float x\nproperty float y\nproperty float z\nend_header\n" +
                            std::string("\xff\xff\xff\x7f", 4));
  ExpectBad(Path("list.ply"), "truncated or malformed PLY data");
  WriteText("novertex.ply", "ply\nformat ascii 1.0\nelement face 0\nend_header\n");
  ExpectBad(Path("novertex.ply"), "no 'vertex' element");
  // A bag whose first record claims a 4 GB header (rosbag would allocate it).
  WriteText("huge.bag", "#ROSBAG V2.0\n" + std::string("\xff\xff\xff\xff", 4) + "op=\x03");
  ReadOptions o;
  o.topic = "/points";
  ExpectBad(Path("huge.bag"), "corrupt ROS bag: a record header runs past the end", o);
  // OctoMap: a tree whose inner nodes go on deeper than 16 levels (OctoMap itself would recurse
  // until the stack overflows), and one whose node count disagrees with its header.
  const std::string bt_head = "# Octomap OcTree binary file\nid OcTree\nsize 40\nres 0.05\ndata\n";
  WriteText("deep.bt", bt_head + std::string(40, '\x03'));  // child 0 of every node has children
  try {
    maps::io::ReadOccupancyBt(Path("deep.bt"));
    ADD_FAILURE() << "deep.bt read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("below the tree's 16 levels"), std::string::npos) << e.what();
  }
  WriteText("count.bt", "# Octomap OcTree binary file\nid OcTree\nsize 5\nres 0.05\ndata\n" + std::string("\x02\0", 2));
  try {
    maps::io::ReadOccupancyBt(Path("count.bt"));
    ADD_FAILURE() << "count.bt read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("2 nodes, the header says 5"), std::string::npos) << e.what();
  }
}

TEST(SegmentErrors, NothingUsableLeft) {
  Cloud c;
  EXPECT_THROW(SegmentCloud(c, {}), InputError);
  for (int i = 0; i < 50; ++i) c.points.emplace_back(static_cast<float>(i) * 10.0f, 0.0f, 0.0f);  // isolated points
  EXPECT_THROW(SegmentCloud(c, {}), InputError);
  PerceptionConfig crop;
  crop.crop_max = Eigen::Vector3d(-1000, -1000, -1000);
  crop.crop_min = Eigen::Vector3d(-2000, -2000, -2000);
  EXPECT_THROW(SegmentCloud(c, crop), InputError);
  PerceptionConfig bad;
  bad.voxel_m = -1.0;
  EXPECT_THROW(SegmentCloud(c, bad), std::invalid_argument);
}

TEST(PerceptionConfigYaml, RoundTripsAndRefusesUnknownKeys) {
  PerceptionConfig c;
  c.voxel_m = 0.04;
  c.grow_angle_rad = slip::DegToRad(7.0);
  c.gravity = ParseGravity("rpy:0,10,0");
  const PerceptionConfig back = PerceptionConfigFromYaml(PerceptionConfigToYaml(c));
  EXPECT_DOUBLE_EQ(back.voxel_m, 0.04);
  EXPECT_NEAR(back.grow_angle_rad, c.grow_angle_rad, 1e-12);
  EXPECT_NEAR(back.gravity.rotation.angularDistance(c.gravity.rotation), 0.0, 1e-9);
  EXPECT_THROW(PerceptionConfigFromYaml("voxel: {sise_m: 0.1}\n", "p.yaml"), std::runtime_error);
  try {
    PerceptionConfigFromYaml("growing: {angle_deg: fast}\n", "p.yaml");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml: growing.angle_deg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PerceptionConfigFromYaml("voxel: {size_m: -0.1}\n"), std::runtime_error);
  EXPECT_THROW(ParseGravity("up"), std::invalid_argument);
  EXPECT_THROW(ParseGravity("0,0,0"), std::invalid_argument);
}

TEST_F(Readers, GravityAsUpVectorRotationOrAutomaticLevelsATiltedCloud) {
  // The cloud as a sensor pitched 20° about x would record it: p_cloud = Rx(−20°) p_world.
  const Eigen::Matrix3f Rcw = Eigen::AngleAxisf(static_cast<float>(slip::DegToRad(-20.0)), Eigen::Vector3f::UnitX()).toRotationMatrix();
  // A scene with level ground (automatic levelling makes the dominant plane level).
  const maps::GeneratedScene scene = maps::MakeGeneratedScene("ramp");
  Cloud level;
  level.points = maps::SampleLidar(scene.truth, scene.sensors, scene.lidar, 3).points_W;
  Cloud tilted;
  for (const auto& p : level.points) tilted.points.push_back(Rcw * p);
  const Eigen::Vector3d up_in_cloud = Rcw.cast<double>() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d n_ramp = scene.truth.surfaces()[scene.truth.SurfaceAt(1.0, 0.0)].n_W;
  auto angle = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); };
  for (const std::string g : {"up", "rpy", "auto"}) {
    SCOPED_TRACE(g);
    PerceptionConfig c;
    std::ostringstream os;
    os.precision(12);
    if (g == "up") os << up_in_cloud.x() << "," << up_in_cloud.y() << "," << up_in_cloud.z();
    if (g == "rpy") os << "rpy:20,0,0";
    if (g == "auto") os << "auto";
    c.gravity = ParseGravity(os.str());
    const SegmentResult r = SegmentCloud(tilted, c);
    // The up axis used, in the cloud frame, and the levelled surfaces.
    EXPECT_LT(angle(r.up_in_cloud, up_in_cloud), slip::DegToRad(g == "auto" ? 0.3 : 1e-4));
    const maps::SurfaceId ramp = r.map.SurfaceAt(1.0, 0.0);
    ASSERT_GE(ramp, 0);
    EXPECT_LT(angle(r.map.surfaces()[ramp].n_W, n_ramp), slip::DegToRad(0.3));
  }
  const SegmentResult raw = SegmentCloud(tilted, {});
  EXPECT_GT(slip::RadToDeg(raw.map.surfaces()[0].InclinationRad()), 10.0) << "not levelled: tilted";
}

}  // namespace
}  // namespace slipnav::perception
