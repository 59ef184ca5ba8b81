// The pipeline on real recorded clouds (../shared/realdata; this test is registered only where that
// folder exists). Each expectation below was checked by hand first against the cloud's SOURCE.md
// and preview: levelled or not, invalid returns as zeros, organized or not, duplicates.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/perception/pipeline.h"
#include "slipnav/slip/conventions.h"

namespace slipnav::perception {
namespace {

const std::string kDir = SLIPNAV_REALDATA_DIR;

double SlopeDeg(const maps::PlanarSurface& s) { return slip::RadToDeg(s.InclinationRad()); }

// The largest traversable surface.
const maps::PlanarSurface& Floor(const maps::TerrainMap& m) {
  const maps::PlanarSurface* best = nullptr;
  for (const auto& s : m.surfaces())
    if (s.traversable && (!best || s.area_m2 > best->area_m2)) best = &s;
  EXPECT_NE(best, nullptr);
  return *best;
}

SegmentResult Segment(const std::string& file, PerceptionConfig config, ReadReport* rr) {
  const Cloud cloud = ReadCloud(kDir + "/" + file, {}, rr);
  return SegmentCloud(cloud, config);
}

int CountSurfaces(const maps::TerrainMap& m, bool traversable, double min_slope_deg, double max_slope_deg,
                  double min_area_m2 = 0.1) {
  int n = 0;
  for (const auto& s : m.surfaces())
    n += s.traversable == traversable && SlopeDeg(s) >= min_slope_deg && SlopeDeg(s) <= max_slope_deg &&
         s.area_m2 >= min_area_m2;
  return n;
}

TEST(RealData, DrcTiltedStepsLevelledLab) {
  // z up, gravity-aligned (floor normal tilt 0.2°); tilted cinder-block steps of 5–15°; walls.
  ReadReport rr;
  const SegmentResult r = Segment("drc_tilted_steps/tilted-steps.pcd", {}, &rr);
  EXPECT_EQ(rr.points_in_file, 181648);
  const auto& floor = Floor(r.map);
  EXPECT_LT(SlopeDeg(floor), 1.0);
  EXPECT_GT(floor.area_m2, 8.0);
  EXPECT_NEAR(floor.HeightAt(0.0, 0.0), -0.02, 0.03);
  EXPECT_GE(CountSurfaces(r.map, true, 5.0, 16.0), 3) << "tilted steps as separate inclined surfaces";
  EXPECT_GE(CountSurfaces(r.map, false, 80.0, 90.0, 1.0), 2) << "walls as near-vertical obstacles";
  // The blocks' sides (checked by hand in the cloud: 0.25–0.3 m tall along the step block at
  // x 0.4–1.8 m, y −0.8–0.3 m) as vertical obstacle faces standing on the floor.
  int sides = 0;
  for (const auto& s : r.map.surfaces()) {
    if (s.traversable || SlopeDeg(s) < 88.0) continue;
    double z0 = 1e9, z1 = -1e9, x = 0.0, y = 0.0;
    for (const auto& p : s.boundary_W) {
      z0 = std::min(z0, p.z());
      z1 = std::max(z1, p.z());
      x += p.x() / static_cast<double>(s.boundary_W.size());
      y += p.y() / static_cast<double>(s.boundary_W.size());
    }
    sides += z0 < 0.05 && z1 > 0.15 && z1 < 0.5 && x > 0.3 && x < 1.9 && y > -0.9 && y < 0.4;
  }
  EXPECT_GE(sides, 1) << "the step block's sides as risers";
  EXPECT_FALSE(r.occupancy.occupied_W.empty());
}

TEST(RealData, DrcTerrainFieldNeedsLevelling) {
  // Sensor frame pitched ~10°: floor normal ≈ (−0.170, 0.005, 0.985); many 6–20° tiles.
  PerceptionConfig c;
  c.gravity = ParseGravity("auto");
  ReadReport rr;
  const SegmentResult r = Segment("drc_terrain_med/terrain_med.pcd", c, &rr);
  const Eigen::Vector3d stated = Eigen::Vector3d(-0.170, 0.005, 0.985).normalized();
  EXPECT_LT(slip::RadToDeg(std::acos(std::min(1.0, r.up_in_cloud.dot(stated)))), 1.0);
  EXPECT_LT(SlopeDeg(Floor(r.map)), 1.0) << "the floor is level after levelling";
  EXPECT_GE(CountSurfaces(r.map, true, 6.0, 20.0), 5) << "inclined tiles";
  // Without levelling the same floor is ~10° off.
  const SegmentResult raw = Segment("drc_terrain_med/terrain_med.pcd", {}, &rr);
  EXPECT_NEAR(SlopeDeg(Floor(raw.map)), 9.8, 1.0);
}

TEST(RealData, AnymalStairsFromAnElevationMap) {
  // A 2 cm elevation map exported as points (each cell ~6×): four 0.17 m risers to a landing.
  ReadReport rr;
  const SegmentResult r = Segment("anymal_stairs_elevmap/06.pcd", {}, &rr);
  EXPECT_EQ(rr.points_in_file, 107772);
  std::vector<double> levels;
  for (const auto& s : r.map.surfaces()) {
    if (!s.traversable || SlopeDeg(s) > 5.0 || s.area_m2 < 0.1) continue;
    const Eigen::Vector3d c = maps::PolygonCentroid(s.boundary_W);
    levels.push_back(c.z());
  }
  std::sort(levels.begin(), levels.end());
  // Distinct tread levels, 0.1–0.25 m apart.
  std::vector<double> treads;
  for (double z : levels)
    if (treads.empty() || z - treads.back() > 0.08) treads.push_back(z);
  ASSERT_GE(treads.size(), 4u);
  for (std::size_t i = 1; i < treads.size(); ++i) {
    EXPECT_GT(treads[i] - treads[i - 1], 0.10);
    EXPECT_LT(treads[i] - treads[i - 1], 0.25);
  }
  int risers = 0;
  for (const auto& e : r.map.edges())
    risers += e.shape == maps::EdgeShape::kStep && e.step_height_m > 0.10 && e.step_height_m < 0.22;
  EXPECT_GE(risers, 3) << "step edges between treads";
}

TEST(RealData, Hdl32SensorFrameScan) {
  // Sensor frame; ground 1.98 m below the sensor, its normal 5.8° from the sensor's z; (0,0,0) = no return.
  PerceptionConfig c;
  c.gravity = ParseGravity("auto");
  ReadReport rr;
  const SegmentResult r = Segment("hdl32_outdoor_scan/251370668.pcd", c, &rr);
  EXPECT_GT(rr.dropped_zero, 1000);
  EXPECT_NEAR(slip::RadToDeg(std::acos(r.up_in_cloud.z())), 5.8, 1.0);
  const auto& floor = Floor(r.map);
  EXPECT_LT(SlopeDeg(floor), 1.5);
  EXPECT_GT(floor.area_m2, 5.0);
  // The ground plane 1.98 m below the sensor (the cloud frame's origin): its offset after levelling.
  EXPECT_NEAR(floor.offset_m, 1.98, 0.1);
}

TEST(RealData, Ouster128OrganizedWithZeros) {
  // Organized 1875 × 128, invalid returns as (0, 0, 0); z up, ground at z ≈ +0.05, tilt 1.8°.
  ReadReport rr;
  const SegmentResult r = Segment("ouster128_campus_road/000002.pcd", {}, &rr);
  EXPECT_TRUE(rr.organized);
  EXPECT_EQ(rr.points_in_file, 240000);
  EXPECT_EQ(rr.dropped_zero + static_cast<std::int64_t>(r.points_world.size()), 240000);
  EXPECT_GT(rr.dropped_zero, 10000);
  const auto& floor = Floor(r.map);
  EXPECT_LT(SlopeDeg(floor), 3.0);
  EXPECT_GT(floor.area_m2, 20.0);
  EXPECT_GT(r.voxel_m, 0.05) << "a sparse scan: the pipeline coarsened its voxels";
  // Its ring field: a beam per valid point, 128 beams, each at most one return per column (one
  // beam of this scan returns nothing).
  const Cloud c = ReadCloud(kDir + "/ouster128_campus_road/000002.pcd");
  ASSERT_EQ(c.ring.size(), c.points.size());
  std::vector<int> per_ring(128, 0);
  for (const std::uint16_t b : c.ring) {
    ASSERT_LT(b, 128);
    ++per_ring[b];
  }
  EXPECT_LE(*std::max_element(per_ring.begin(), per_ring.end()), 1875);
  EXPECT_EQ(std::count(per_ring.begin(), per_ring.end(), 0), 1);
}

// The real OS1-128 scan, levelled automatically, on one, two and eight threads: the same terrain
// map and the same surface for every point, bit for bit.
TEST(RealData, Ouster128SameMapOnAnyThreadCount) {
  const Cloud cloud = ReadCloud(kDir + "/ouster128_campus_road/000002.pcd");
  PerceptionConfig c;
  c.gravity = ParseGravity("auto");
  c.threads = 1;
  const SegmentResult one = SegmentCloud(cloud, c);
  for (const int threads : {2, 8}) {
    SCOPED_TRACE(threads);
    c.threads = threads;
    const SegmentResult many = SegmentCloud(cloud, c);
    EXPECT_EQ(maps::io::TerrainMapToJson(many.map), maps::io::TerrainMapToJson(one.map));
    EXPECT_EQ(many.point_surface, one.point_surface);
  }
}

// The 128-beam scan coarsens to 0.2 m voxels; starting there skips the finer passes and gives the
// same map, bit for bit (what a stream of this sensor's scans can do).
TEST(RealData, Ouster128StartedAtItsFinalVoxelGivesTheSameMap) {
  const Cloud cloud = ReadCloud(kDir + "/ouster128_campus_road/000002.pcd");
  PerceptionConfig c;
  c.gravity = ParseGravity("auto");
  const SegmentResult coarsened = SegmentCloud(cloud, c);
  ASSERT_DOUBLE_EQ(coarsened.voxel_m, 0.2);
  const SegmentResult started = SegmentCloud(cloud, CoarsenedTo(c, coarsened.voxel_m));
  EXPECT_EQ(started.voxel_m, coarsened.voxel_m);
  EXPECT_EQ(maps::io::TerrainMapToJson(started.map), maps::io::TerrainMapToJson(coarsened.map));
  EXPECT_EQ(started.point_surface, coarsened.point_surface);
  EXPECT_EQ(started.occupancy.occupied_W, coarsened.occupancy.occupied_W);
}

TEST(RealData, QuadrupedCurbStep) {
  // A 1.38 × 0.20 m strip: lower level z ≈ −0.63, a 0.16 m curb, grass on the upper level.
  ReadReport rr;
  const SegmentResult r = Segment("quadruped_depth_curb/curb_w_grass.pcd", {}, &rr);
  std::vector<double> z;
  for (const auto& s : r.map.surfaces()) {
    if (!s.traversable) continue;
    const Eigen::Vector3d ctr = maps::PolygonCentroid(s.boundary_W);
    z.push_back(s.HeightAt(ctr.x(), ctr.y()));
  }
  ASSERT_GE(z.size(), 2u);
  std::sort(z.begin(), z.end());
  EXPECT_NEAR(z.front(), -0.63, 0.03);
  EXPECT_NEAR(z.back() - z.front(), 0.16, 0.08);
}

}  // namespace
}  // namespace slipnav::perception
