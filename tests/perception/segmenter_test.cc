// A Segmenter kept across a stream of clouds: each result is the one-shot pipeline's on the same
// cloud (its kept memory changes the speed, never the result), and it does keep and reuse memory.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <sys/resource.h>

#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/perception/pipeline.h"

namespace slipnav::perception {
namespace {

Cloud Field(double length_m, std::uint64_t seed) {
  const maps::GeneratedScene s = maps::MakeTerrainField(length_m);
  Cloud c;
  c.points = maps::SampleLidar(s.truth, s.sensors, s.lidar, seed).points_W;
  return c;
}

Cloud Scene(const std::string& name) {
  const maps::GeneratedScene s = maps::MakeGeneratedScene(name);
  Cloud c;
  c.points = maps::SampleLidar(s.truth, s.sensors, s.lidar, 3).points_W;
  return c;
}

void ExpectSame(const SegmentResult& a, const SegmentResult& b) {
  EXPECT_EQ(maps::io::TerrainMapToJson(a.map), maps::io::TerrainMapToJson(b.map));
  EXPECT_EQ(a.point_surface, b.point_surface);
  EXPECT_EQ(a.points_world, b.points_world);
  EXPECT_EQ(a.occupancy.occupied_W, b.occupancy.occupied_W);
  EXPECT_EQ(a.voxels, b.voxels);
  EXPECT_EQ(a.outlier_voxels, b.outlier_voxels);
  EXPECT_EQ(a.cropped_points, b.cropped_points);
  EXPECT_EQ(a.voxel_m, b.voxel_m);
  EXPECT_TRUE(a.R_world_cloud.isApprox(b.R_world_cloud, 0.0));
}

TEST(Segmenter, StreamOfCloudsGivesTheOneShotResults) {
  // A mid-sized field, a smaller scene, a larger field, then the first again: the kept arrays are
  // reused larger and smaller than needed, and a result object is reused too.
  const std::vector<Cloud> clouds = {Field(12.0, 1), Scene("step"), Field(20.0, 2), Field(12.0, 1)};
  Segmenter segmenter;
  SegmentResult reused;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    SCOPED_TRACE("cloud " + std::to_string(i));
    const SegmentResult one_shot = SegmentCloud(clouds[i], {});
    ASSERT_GE(one_shot.map.surfaces().size(), 2u);
    segmenter.Segment(clouds[i], &reused);
    ExpectSame(reused, one_shot);
    ExpectSame(segmenter.Segment(clouds[i]), one_shot);
  }
}

// The per-voxel stages on threads: one, two, three and eight threads give the same map, bit for
// bit, on a multi-pose field and on a single HDL-32 scan (whose ring march runs on threads too).
TEST(Segmenter, AnyThreadCountGivesTheSameMap) {
  const maps::GeneratedScene step = maps::MakeGeneratedScene("step");
  Cloud scan;
  maps::SensorPose pose = step.sensors.front();
  pose.position_W.z() = 1.0;  // 1 m above the lower level
  scan.points = maps::SampleLidar(step.truth, {pose}, maps::RealLidarModel("hdl32"), 5).points_W;
  scan.sensor_m = pose.position_W;
  for (const Cloud& c : {Field(12.0, 1), scan}) {
    PerceptionConfig one;
    one.threads = 1;
    const SegmentResult reference = SegmentCloud(c, one);
    ASSERT_GE(reference.map.surfaces().size(), 2u);
    for (const int threads : {2, 3, 8}) {
      SCOPED_TRACE(threads);
      PerceptionConfig many;
      many.threads = threads;
      ExpectSame(SegmentCloud(c, many), reference);
    }
  }
}

// A sparse single scan coarsens its voxel; a configuration that starts at the voxel it ends at
// (CoarsenedTo) gives the same map, bit for bit, and a voxel no coarsening reaches is refused.
TEST(Segmenter, StartingAtTheVoxelAScanCoarsensToGivesTheSameMap) {
  const maps::GeneratedScene field = maps::MakeTerrainField(60.0);
  for (const char* sensor : {"vlp16", "hdl32"}) {
    SCOPED_TRACE(sensor);
    maps::SensorPose pose = field.sensors[field.sensors.size() / 2];
    pose.position_W.z() = field.truth.HeightAt(pose.position_W.x(), pose.position_W.y()).value_or(0.0) + 1.0;
    Cloud scan;
    // Every 8th return: rings as sparse along their arcs as a far scan's, which coarsen the voxel.
    const std::vector<Eigen::Vector3f> all = maps::SampleLidar(field.truth, {pose}, maps::RealLidarModel(sensor), 7).points_W;
    for (std::size_t i = 0; i < all.size(); i += 8) scan.points.push_back(all[i]);
    scan.sensor_m = pose.position_W;
    const PerceptionConfig c;
    const SegmentResult coarsened = SegmentCloud(scan, c);
    ASSERT_GT(coarsened.voxel_m, c.voxel_m);  // the scan did coarsen
    const PerceptionConfig start = CoarsenedTo(c, coarsened.voxel_m);
    EXPECT_EQ(start.voxel_m, coarsened.voxel_m);
    EXPECT_DOUBLE_EQ(start.neighbour_radius_m / c.neighbour_radius_m, coarsened.voxel_m / c.voxel_m);
    EXPECT_EQ(start.boundary_simplify_m, c.boundary_simplify_m);
    ExpectSame(SegmentCloud(scan, start), coarsened);
  }
  EXPECT_EQ(CoarsenedTo(PerceptionConfig{}, 0.05).voxel_m, 0.05);
  EXPECT_THROW(CoarsenedTo(PerceptionConfig{}, 0.15), std::invalid_argument);  // not a doubling
  EXPECT_THROW(CoarsenedTo(PerceptionConfig{}, 0.4), std::invalid_argument);   // beyond max_voxel_m
}

// Whether a voxel is too fine is judged on the grid's own neighbourhoods, before a single scan's
// ring gaps are bridged. Twenty straight rings on level ground, 5 voxels apart, each a row of
// returns at the centres of three cells in every four (voxels of 1/16 m, every coordinate exact):
// within the neighbourhood's two cells a voxel has 3, 2 or 3 neighbours, so every voxel is an
// outlier, though bridged to the rings on either side most are not; at twice the voxel every cell
// of a row is occupied, and only the two at each end of a row have fewer than 4 neighbours (4 of 24).
// So the voxel is doubled once.
TEST(Segmenter, TheVoxelCoarsensOnTheGridsOwnNeighbourhoods) {
  constexpr double kVoxel = 1.0 / 16.0;
  Cloud rings;
  for (int j = 0; j < 20; ++j)
    for (int cell = 0; cell < 48; ++cell)
      if (cell % 4 != 3) rings.points.emplace_back(4.0 + (5 * j + 0.5) * kVoxel, (cell + 0.5) * kVoxel - 1.5, 0.0);
  PerceptionConfig c;
  c.voxel_m = kVoxel;
  c.neighbour_radius_m = 2.1 * kVoxel;  // two cells, as 11 cm are of 5 cm
  c.max_voxel_m = 2.0 * kVoxel;
  PerceptionConfig fine = c;
  fine.max_voxel_m = kVoxel;  // no coarsening: the rings at the fine voxel with their gaps bridged
  const SegmentResult bridged = SegmentCloud(rings, fine);
  ASSERT_EQ(bridged.voxels, static_cast<std::int64_t>(rings.points.size()));
  EXPECT_LE(bridged.outlier_voxels, bridged.voxels * 3 / 10) << "bridged, few of the fine voxels are outliers";
  EXPECT_DOUBLE_EQ(SegmentCloud(rings, c).voxel_m, 2.0 * kVoxel);
}

TEST(Segmenter, KeepsAndReusesItsWorkingMemory) {
  const Cloud cloud = Field(12.0, 1);  // ~250 k points: arrays over the 4 MiB of a kept block
  Segmenter segmenter;
  EXPECT_EQ(segmenter.RetainedBytes(), 0u);
  segmenter.Segment(cloud);
  const std::size_t kept = segmenter.RetainedBytes();
  EXPECT_GE(kept, std::size_t{8} << 20);
  // The same cloud again takes the same blocks back: nothing new is kept.
  segmenter.Segment(cloud);
  EXPECT_EQ(segmenter.RetainedBytes(), kept);
  segmenter.ReleaseMemory();
  EXPECT_EQ(segmenter.RetainedBytes(), 0u);
  // A moved-from segmenter's memory travels with it; the moved-from one still works.
  segmenter.Segment(cloud);
  Segmenter moved = std::move(segmenter);
  EXPECT_EQ(moved.RetainedBytes(), kept);
  EXPECT_EQ(maps::io::TerrainMapToJson(segmenter.Segment(cloud).map), maps::io::TerrainMapToJson(moved.Segment(cloud).map));
}

// Minor page faults of this process so far: the kernel providing memory it had not provided yet
// (or had been handed back).
long MinorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// Whether the process allocates through glibc's malloc: AddressSanitizer's allocator keeps what is
// freed in quarantine, so that every call takes fresh pages by design.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kGlibcHeap = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kGlibcHeap = false;
#else
constexpr bool kGlibcHeap = true;
#endif
#else
constexpr bool kGlibcHeap = true;
#endif

TEST(Segmenter, ACallAfterTheFirstTakesNoFreshMemory) {
  // A small cloud, whose arrays are mostly under the 4 MiB of a huge block: were they freed to the
  // heap, glibc would hand its top back to the kernel at the end of every call and each call would
  // fault a few MB in again; and a larger one.
  for (const double length_m : {5.0, 12.0}) {
    SCOPED_TRACE(length_m);
    const Cloud cloud = Field(length_m, 1);
    Segmenter segmenter;
    SegmentResult r;
    segmenter.Segment(cloud, &r);
    const std::string first = maps::io::TerrainMapToJson(r.map);
    segmenter.Segment(cloud, &r);
    const long before = MinorFaults();
    segmenter.Segment(cloud, &r);
    const long faults = MinorFaults() - before;
    EXPECT_EQ(maps::io::TerrainMapToJson(r.map), first);
    // 3 MB at most, where arrays freed to the heap make about 1500 faults (6 MB) on the 5 m field.
    if (kGlibcHeap) {
      EXPECT_LT(faults, 750) << cloud.points.size() << " points";
    }
  }
}

TEST(Segmenter, TakingTheCloudsPointsGivesTheSameResult) {
  // A tilted cloud (levelled by a given up direction): the points taken over and levelled in place
  // are the levelled copy, and the map the one of the cloud left alone.
  Cloud cloud = Field(12.0, 2);
  const Eigen::Matrix3f tilt = Eigen::AngleAxisf(0.1f, Eigen::Vector3f(0.6f, 0.8f, 0.0f)).toRotationMatrix();
  for (auto& p : cloud.points) p = tilt * p;
  PerceptionConfig config;
  config.gravity.mode = Gravity::Mode::kUp;
  config.gravity.up = (tilt.cast<double>() * Eigen::Vector3d::UnitZ());
  const SegmentResult reference = SegmentCloud(cloud, config);
  Cloud taken = cloud;
  ExpectSame(SegmentCloud(std::move(taken), config), reference);
  EXPECT_TRUE(taken.points.empty());
  // In a stream, once with the points copied and once taken.
  Segmenter segmenter(config);
  SegmentResult r;
  segmenter.Segment(cloud, &r);
  ExpectSame(r, reference);
  Cloud again = cloud;
  segmenter.Segment(std::move(again), &r);
  ExpectSame(r, reference);
}

TEST(Segmenter, ASegmenterInsideAnotherOnesProgressCallback) {
  // A progress callback that segments another cloud (its own Segmenter) on the same thread: both
  // results are the one-shot ones, and the outer Segmenter still keeps its memory.
  const Cloud outer_cloud = Field(12.0, 1), inner_cloud = Scene("step");
  Segmenter outer, inner;
  SegmentResult inner_result;
  bool ran = false;
  const SegmentResult r = outer.Segment(outer_cloud, [&](std::string_view stage, double) {
    if (stage != "region growing" || ran) return;
    ran = true;
    inner.Segment(inner_cloud, &inner_result);
  });
  ASSERT_TRUE(ran);
  ExpectSame(r, SegmentCloud(outer_cloud, {}));
  ExpectSame(inner_result, SegmentCloud(inner_cloud, {}));
  Segmenter plain;
  plain.Segment(outer_cloud);
  EXPECT_EQ(outer.RetainedBytes(), plain.RetainedBytes());
}

TEST(Segmenter, RefusesABadConfigurationAtConstruction) {
  PerceptionConfig c;
  c.voxel_m = -0.05;
  try {
    Segmenter s(c);
    FAIL() << "accepted voxel.size_m = -0.05";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("voxel.size_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slipnav::perception
