// The ring gaps of a single scan (perception/src/scan_gaps.h), white-box, against the geometry of
// two planes: a level patch and a 10° rise beyond a ring gap, seen from a sensor at the origin.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scan_gaps.h"

namespace slipnav::perception::internal {
namespace {

constexpr double kTilt = 10.0 * M_PI / 180.0;

// A scene of two regions split at x = split_x (6.5 m), on 0.2 m voxels, each with its plane (what
// the stages before BridgeScanGaps give).
struct Scene {
  VoxelGrid g;
  Regions r;
  explicit Scene(const std::vector<Eigen::Vector3f>& pts, double split_x = 6.5) {
    BuildVoxelGrid(pts, BigVector<char>(pts.size(), 1), {}, 0.2, &g);
    r.outlier.assign(g.Size(), 0);
    r.label.assign(g.Size(), -1);
    r.moments.assign(2, Moments{});
    for (std::size_t v = 0; v < g.Size(); ++v) {
      const int k = g.WorldCentroid(static_cast<std::int32_t>(v)).x() < split_x ? 0 : 1;
      r.label[v] = k;
      r.moments[k].Add(g.MomentsOf(v));
    }
    for (const Moments& m : r.moments) r.plane.push_back(FitPlane(m));
  }
  double X(const Eigen::Vector2i& cell) const { return g.origin.x() + (cell.x() + 0.5) * g.size; }
};

// Level ground over x ∈ [4, 6] m, 2 m wide, and past a gap with no returns, `beyond(x, y)` the
// height of the ground over x ∈ [x0, x1] (every `dx`).
template <class Height>
std::vector<Eigen::Vector3f> LevelGroundAnd(double x0, double x1, double dx, Height beyond) {
  std::vector<Eigen::Vector3f> pts;
  for (double y = -1.0; y < 1.0; y += 0.04) {
    for (double x = 4.0; x < 6.0; x += 0.04) pts.emplace_back(x, y, 0.0);
    for (double x = x0; x < x1; x += dx) pts.emplace_back(x, y, beyond(x));
  }
  return pts;
}

// The level ground and ground rising at 10° from the line x = 6.5 m (plus `raise_m`) over
// x ∈ [7, 9] m.
Scene TwoPlanes(double raise_m) {
  return Scene(LevelGroundAnd(7.0, 9.0, 0.04, [&](double x) { return std::tan(kTilt) * (x - 6.5) + raise_m; }));
}

PerceptionConfig Config(double crease_max_deg) {
  PerceptionConfig c;
  c.voxel_m = 0.2;
  c.neighbour_radius_m = 0.44;
  c.scan_gap_crease_max_rad = crease_max_deg * M_PI / 180.0;
  c.threads = 1;
  return c;
}

TEST(ScanGaps, AGapWhereTwoPlanesMeetIsEachPlanesGroundUpToTheirLine) {
  Scene s = TwoPlanes(0.0);
  const GapFill fill = BridgeScanGaps(s.g, Config(10.0), Eigen::Vector2d::Zero(), &s.r);
  ASSERT_EQ(fill.cells.size(), 2u);
  ASSERT_FALSE(fill.cells[0].empty());
  ASSERT_FALSE(fill.cells[1].empty());
  // The level plane's cells run up to x = 6.5 m, the rise's from it (a cell's centre within one
  // cell of the line, the voxels' centroids a few centimetres inside their patches).
  for (const auto& q : fill.cells[0]) EXPECT_LT(s.X(q), 6.5 + 0.2) << q.transpose();
  for (const auto& q : fill.cells[1]) EXPECT_GT(s.X(q), 6.5 - 0.2) << q.transpose();
  // One meeting point per ray across the gap, on the line where the planes meet (10 rays at least
  // over the 2 m width), between the two voxels of its ray.
  ASSERT_GE(fill.creases.size(), 10u);
  for (const auto& k : fill.creases) {
    EXPECT_NEAR(s.g.origin.x() + k.at.x(), 6.5, 0.05);
    EXPECT_EQ(s.r.label[k.a], 0);
    EXPECT_EQ(s.r.label[k.b], 1);
  }
  // The regions stay two: 10° apart, their union is no plane.
  EXPECT_TRUE(s.r.plane[0].valid && s.r.plane[1].valid);
}

TEST(ScanGaps, NoGroundAcrossAGapTooSteepAChangeOrAStep) {
  {  // the slope changes by more than crease_max (and no ramp is taken instead)
    Scene s = TwoPlanes(0.0);
    PerceptionConfig c = Config(5.0);
    c.scan_gap_ramp_max_rad = 0.0;
    const GapFill fill = BridgeScanGaps(s.g, c, Eigen::Vector2d::Zero(), &s.r);
    EXPECT_TRUE(fill.cells[0].empty() && fill.cells[1].empty() && fill.creases.empty() && fill.ramps.empty());
  }
  {  // raised 0.2 m: the planes meet at x = 5.37 m, under the level patch, 11 cm apart at its edge;
     // a ramp from the patch's end (x ≈ 5.9 m, z = 0) to the rise's (7.1 m, 0.30 m) would tilt 14°
    Scene s = TwoPlanes(0.2);
    const GapFill fill = BridgeScanGaps(s.g, Config(10.0), Eigen::Vector2d::Zero(), &s.r);
    EXPECT_TRUE(fill.cells[0].empty() && fill.cells[1].empty() && fill.creases.empty() && fill.ramps.empty());
  }
}

// The level ground and one ring arc 4 cm deep at x = 7 m, `dz_m` above it: the arc a region of its
// own, its plane meaningless across it.
Scene PatchAndArc(double dz_m) {
  return Scene(LevelGroundAnd(7.0, 7.04, 0.01, [&](double) { return dz_m; }));
}

TEST(ScanGaps, AGapUpToARingArcOnAWidePlaneIsThatPlanesGround) {
  // Planes merge where each side lies within 1 cm of their union's: the arc 2.5 cm above is no
  // part of the level plane, but within a step (4 cm) of it.
  PerceptionConfig c = Config(10.0);
  c.assign_rms_m = 0.01;
  {
    Scene s = PatchAndArc(0.025);
    const GapFill fill = BridgeScanGaps(s.g, c, Eigen::Vector2d::Zero(), &s.r);
    ASSERT_TRUE(s.r.plane[1].valid);  // not merged
    ASSERT_FALSE(fill.cells[0].empty());
    EXPECT_TRUE(fill.cells[1].empty());
    EXPECT_TRUE(fill.creases.empty());  // the arc's end, no line where two planes meet
    double far = 0.0;
    for (const auto& q : fill.cells[0]) far = std::max(far, s.g.origin.x() + (q.x() + 0.5) * s.g.size);
    EXPECT_GT(far, 6.8);  // the level ground's cells reach the arc ...
    EXPECT_LT(far, 7.2);  // ... and stop there
  }
  {  // 6 cm above: a step, its foot unobserved
    Scene s = PatchAndArc(0.06);
    const GapFill fill = BridgeScanGaps(s.g, c, Eigen::Vector2d::Zero(), &s.r);
    EXPECT_TRUE(fill.cells[0].empty() && fill.cells[1].empty());
  }
}

// The level ground and, beyond the gap, level ground over x ∈ [7, 9] m at height h_m.
Scene ParallelBeyond(double h_m) {
  return Scene(LevelGroundAnd(7.0, 9.0, 0.04, [&](double) { return h_m; }));
}

TEST(ScanGaps, AGapBetweenParallelPlanesIsARampThroughTheRingsEnds) {
  // Level at z = 0 to x = 6 m and level at z = 0.1 m from x = 7 m: the planes never meet. The
  // ends of the two patches along each ray are the last and first voxel columns, their centroids
  // at x = 5.88 m and 7.08 m (the points every 4 cm over each 0.2 m column), so the ramp through
  // them rises 0.1 m over 1.2 m: atan(0.1 / 1.2) = 4.76° about y.
  Scene s = ParallelBeyond(0.1);
  const GapFill fill = BridgeScanGaps(s.g, Config(10.0), Eigen::Vector2d::Zero(), &s.r);
  EXPECT_TRUE(fill.cells[0].empty() && fill.cells[1].empty() && fill.creases.empty());
  ASSERT_EQ(fill.ramps.size(), 1u);
  const GapFill::Ramp& ramp = fill.ramps[0];
  EXPECT_EQ(ramp.inner, 0);
  EXPECT_EQ(ramp.outer, 1);
  const Eigen::Vector3d n_expected = Eigen::Vector3d(-0.1, 0.0, 1.2).normalized();
  EXPECT_LT(std::acos(std::min(1.0, ramp.plane.n.dot(n_expected))), 0.2 * M_PI / 180.0) << ramp.plane.n.transpose();
  // Its height (world frame) at the two ends: 0 and 0.1 m.
  const auto height = [&](double x_W) {
    const Eigen::Vector3d q = Eigen::Vector3d(x_W, 0.0, 0.0) - s.g.origin;
    return s.g.origin.z() - (ramp.plane.n.x() * q.x() + ramp.plane.n.y() * q.y() + ramp.plane.d) / ramp.plane.n.z();
  };
  EXPECT_NEAR(height(5.88), 0.0, 0.005);
  EXPECT_NEAR(height(7.08), 0.1, 0.005);
  // Its cells lie in the gap, from the level patch's end to the far patch, along the 2 m width.
  ASSERT_FALSE(ramp.cells.empty());
  double y_min = 1e9, y_max = -1e9;
  for (const auto& q : ramp.cells) {
    EXPECT_GT(s.X(q), 6.0) << q.transpose();
    EXPECT_LT(s.X(q), 7.1) << q.transpose();
    const double y = s.g.origin.y() + (q.y() + 0.5) * s.g.size;
    y_min = std::min(y_min, y), y_max = std::max(y_max, y);
  }
  EXPECT_GT(y_max - y_min, 1.4);
}

TEST(ScanGaps, NoRampWhereTheGroundFallsAwayOrTiltsTooFar) {
  {  // 0.1 m down: the ground falls away beyond the level patch's end, as behind a drop whose
     // riser the sensor cannot see; its shadow stays a gap
    Scene s = ParallelBeyond(-0.1);
    EXPECT_TRUE(BridgeScanGaps(s.g, Config(10.0), Eigen::Vector2d::Zero(), &s.r).ramps.empty());
  }
  {  // 0.25 m up: the ramp would tilt atan(0.25 / 1.2) = 11.8° from both patches, over ramp_max (10°)
    Scene s = ParallelBeyond(0.25);
    EXPECT_TRUE(BridgeScanGaps(s.g, Config(10.0), Eigen::Vector2d::Zero(), &s.r).ramps.empty());
  }
  {  // ... within ramp_max 12°
    Scene s = ParallelBeyond(0.25);
    PerceptionConfig c = Config(10.0);
    c.scan_gap_ramp_max_rad = 12.0 * M_PI / 180.0;
    EXPECT_EQ(BridgeScanGaps(s.g, c, Eigen::Vector2d::Zero(), &s.r).ramps.size(), 1u);
  }
}

// Level ground over x ∈ [8, 10] m, 4 m wide, and past a 2 m gap ground over x ∈ [12, 14] m at
// height 0.2 m + k·y, rolled about x.
Scene RolledBeyond(double k) {
  std::vector<Eigen::Vector3f> pts;
  for (double y = -2.0; y < 2.0; y += 0.04) {
    for (double x = 8.0; x < 10.0; x += 0.04) pts.emplace_back(x, y, 0.0);
    for (double x = 12.0; x < 14.0; x += 0.04) pts.emplace_back(x, y, 0.2 + k * y);
  }
  return Scene(pts, 11.0);
}

TEST(ScanGaps, ARampFollowsTheRingsEndsRunByRun) {
  // The far patch's end line and the level patch's are skew; the ends, 2.2 m apart across the
  // gap, 0.05–0.35 m up on the far side (never within a step of the level plane: no crease).
  {  // k = 0.02: the ends within 2.5 cm (RMS) of one plane: one ramp
    Scene s = RolledBeyond(0.02);
    EXPECT_EQ(BridgeScanGaps(s.g, Config(10.0), Eigen::Vector2d::Zero(), &s.r).ramps.size(), 1u);
  }
  // k = 0.075 (4.3°): no one plane holds both (the far ends ±15 cm about their mean, the best
  // plane ±7.5 cm off them at y = ±2 m, an RMS of about 4 cm); along the rings, runs of ends do,
  // each its own ramp, its ends within 2.5 cm RMS, every ramp rising, together across the width.
  Scene s = RolledBeyond(0.075);
  const GapFill fill = BridgeScanGaps(s.g, Config(10.0), Eigen::Vector2d::Zero(), &s.r);
  ASSERT_GE(fill.ramps.size(), 2u);
  double y_min = 1e9, y_max = -1e9;
  for (const GapFill::Ramp& ramp : fill.ramps) {
    EXPECT_LE(ramp.plane.MeanSquaredDistance(ramp.ends), 0.025 * 0.025);
    EXPECT_LT(ramp.plane.n.x(), 0.0);  // rising along +x, away from the sensor
    for (const auto& q : ramp.cells) {
      const double y = s.g.origin.y() + (q.y() + 0.5) * s.g.size;
      y_min = std::min(y_min, y), y_max = std::max(y_max, y);
    }
  }
  EXPECT_GT(y_max - y_min, 3.0);
}

}  // namespace
}  // namespace slipnav::perception::internal

namespace slipnav::perception::internal {
namespace {

// Dense level ground over x ∈ [4, 6] m and rings of returns 0.6 m apart beyond it, seen from the
// origin: the voxels whose lists the bridging lengthens are the ones it says, the line tests it is
// given are its own, and normals kept where the lists stayed are those computed on the new lists.
TEST(ScanGaps, TheBridgingSaysWhichListsGrewAndKeepsTheOthersNormals) {
  VoxelGrid g;
  const std::vector<Eigen::Vector3f> pts = LevelGroundAnd(7.0, 12.0, 0.6, [](double) { return 0.0; });
  BuildVoxelGrid(pts, BigVector<char>(pts.size(), 1), {}, 0.2, &g);
  PerceptionConfig c = Config(10.0);
  ASSERT_TRUE(BuildNeighbours(c.neighbour_radius_m, 1, &g));
  std::vector<int> before(g.Size());
  std::vector<char> line_like(g.Size());
  Regions early;
  early.voxel_fit.assign(g.Size(), VoxelNormal{});
  for (std::size_t v = 0; v < g.Size(); ++v) {
    before[v] = g.nb_start[v + 1] - g.nb_start[v];
    const Moments m = NeighbourhoodMoments(g, static_cast<std::int32_t>(v));
    const PlaneFit f = FitPlane(m);
    line_like[v] = LineLike(g, m, f) ? 2 : 1;
    if (f.valid) early.voxel_fit[v] = {f.n.cast<float>(), static_cast<float>(f.Curvature())};
  }
  VoxelGrid own = g;
  std::vector<char> gained;
  AddRingNeighbours(c, Eigen::Vector2d::Zero(), &g, &line_like, &gained);
  AddRingNeighbours(c, Eigen::Vector2d::Zero(), &own);  // its own line tests
  ASSERT_EQ(g.nb, own.nb);
  ASSERT_EQ(g.nb_start, own.nb_start);
  int grew = 0, stayed = 0;
  for (std::size_t v = 0; v < g.Size(); ++v) {
    const int after = g.nb_start[v + 1] - g.nb_start[v];
    EXPECT_EQ(gained[v] != 0, after > before[v]) << v;
    grew += after > before[v];
    stayed += after == before[v];
  }
  EXPECT_GT(grew, 20) << stayed << " of " << g.Size();
  EXPECT_GT(stayed, 100) << grew;
  MarkOutliers(g, c, &early);
  ComputeNormals(g, c, &early, &gained);
  Regions fresh;
  MarkOutliers(g, c, &fresh);
  ComputeNormals(g, c, &fresh);
  for (std::size_t v = 0; v < g.Size(); ++v) {
    EXPECT_EQ(early.voxel_fit[v].n, fresh.voxel_fit[v].n) << v;
    EXPECT_EQ(early.voxel_fit[v].curvature, fresh.voxel_fit[v].curvature) << v;
  }
}

// Dense level ground over x ∈ [4, 9] m seen from the origin, its voxels over x ∈ [6.0, 6.4] m
// outliers (no returns: the rays go on past them). The bridging with the march kept from
// AddRingNeighbours, which passed over nothing, marches again where it reached the outliers, and
// finds the same ground across them as a bridging that marches every ray itself.
TEST(ScanGaps, TheKeptMarchBridgesWhatMarchingAgainBridges) {
  std::vector<Eigen::Vector3f> pts;
  for (double y = -1.0; y < 1.0; y += 0.04)
    for (double x = 4.0; x < 9.0; x += 0.04) pts.emplace_back(x, y, 0.0);
  VoxelGrid g;
  BuildVoxelGrid(pts, BigVector<char>(pts.size(), 1), {}, 0.2, &g);
  const PerceptionConfig c = Config(10.0);
  ASSERT_TRUE(BuildNeighbours(c.neighbour_radius_m, 1, &g));
  RingMarch march;
  AddRingNeighbours(c, Eigen::Vector2d::Zero(), &g, nullptr, nullptr, &march);
  ASSERT_EQ(march.none_within.size(), g.Size());
  Regions r;
  r.outlier.assign(g.Size(), 0);
  r.label.assign(g.Size(), 0);
  Moments m;
  int outliers = 0;
  for (std::size_t v = 0; v < g.Size(); ++v) {
    const double x = g.WorldCentroid(static_cast<std::int32_t>(v)).x();
    if (x > 6.0 && x < 6.4) {
      r.outlier[v] = 1;
      r.label[v] = -1;
      ++outliers;
    } else {
      m.Add(g.MomentsOf(v));
    }
  }
  ASSERT_GT(outliers, 10);
  r.moments.assign(1, m);
  r.plane.assign(1, FitPlane(m));
  Regions kept = r;
  const GapFill again = BridgeScanGaps(g, c, Eigen::Vector2d::Zero(), &r);
  const GapFill reused = BridgeScanGaps(g, c, Eigen::Vector2d::Zero(), &kept, &march);
  ASSERT_EQ(again.cells.size(), 1u);
  int across = 0;  // cells bridged over the outliers' columns
  for (const Eigen::Vector2i& q : again.cells[0]) {
    const double x = g.origin.x() + (q.x() + 0.5) * g.size;
    across += x > 6.0 && x < 6.4;
  }
  EXPECT_GT(across, 5);
  EXPECT_EQ(reused.cells, again.cells);
  EXPECT_EQ(reused.creases.size(), again.creases.size());
  EXPECT_EQ(reused.ramps.size(), again.ramps.size());
  EXPECT_EQ(kept.label, r.label);
}

}  // namespace
}  // namespace slipnav::perception::internal
