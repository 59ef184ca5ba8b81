// Perception accuracy on generated scenes, against the generator's exact ground truth (the
// requirements of docs/perception.md):
// with 1 cm range noise, every true surface over 0.25 m² is found (ground as ground, risers and walls
// as obstacles), its normal within 0.5°;
// every true edge between found surfaces is found within 2 cm and 1°; spurious surfaces cover at
// most 2 % of the true area. Matching goes through the points: each true surface is matched to the
// detected surface that holds most of its points.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include <Eigen/Geometry>

#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/perception/pipeline.h"
#include "slipnav/slip/conventions.h"

namespace slipnav::perception {
namespace {

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return slip::RadToDeg(std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0)));
}

// Distance from p to the infinite line through a and b.
double LineDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = (b - a).normalized();
  return ((p - a) - (p - a).dot(u) * u).norm();
}

struct Outcome {
  maps::GeneratedScene scene;
  maps::SampledCloud sampled;
  SegmentResult result;
  std::vector<maps::SurfaceId> match;  // per true surface: detected id, or −1
};

Outcome Segmented(const std::string& name, std::uint64_t seed) {
  Outcome o{maps::MakeGeneratedScene(name), {}, {}, {}};
  o.sampled = maps::SampleLidar(o.scene.truth, o.scene.sensors, o.scene.lidar, seed);
  Cloud cloud;
  cloud.points = o.sampled.points_W;
  o.result = SegmentCloud(cloud, PerceptionConfig{});
  const std::size_t nt = o.scene.truth.surfaces().size();
  std::vector<std::map<std::int32_t, int>> votes(nt);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const std::int32_t t = o.sampled.truth_surface[i], d = o.result.point_surface[i];
    if (t >= 0 && d >= 0) ++votes[t][d];
  }
  o.match.assign(nt, -1);
  for (std::size_t t = 0; t < nt; ++t) {
    int best = 0;
    for (const auto& [d, n] : votes[t])
      if (n > best) {
        best = n;
        o.match[t] = d;
      }
  }
  return o;
}

class GeneratedSceneAccuracy : public ::testing::TestWithParam<std::string> {};

TEST_P(GeneratedSceneAccuracy, SurfacesEdgesAndSpuriousArea) {
  // SLIPNAV_PERCEPTION_SEED replays another noise draw (default 11).
  const char* env = std::getenv("SLIPNAV_PERCEPTION_SEED");
  const Outcome o = Segmented(GetParam(), env ? std::strtoull(env, nullptr, 10) : 11);
  const auto& truth = o.scene.truth.surfaces();
  const auto& found = o.result.map.surfaces();
  double true_area = 0.0, worst_normal = 0.0, worst_pos = 0.0, worst_dir = 0.0;
  int surfaces_checked = 0, edges_checked = 0;
  std::vector<char> matched(found.size(), 0);
  for (std::size_t t = 0; t < truth.size(); ++t) {
    if (!truth[t].traversable) continue;
    true_area += truth[t].area_m2;
    if (truth[t].area_m2 <= 0.25) continue;
    SCOPED_TRACE("true surface " + std::to_string(t));
    ASSERT_GE(o.match[t], 0) << "not found";
    const auto& d = found[o.match[t]];
    EXPECT_LE(AngleDeg(d.n_W, truth[t].n_W), 0.5);
    worst_normal = std::max(worst_normal, AngleDeg(d.n_W, truth[t].n_W));
    ++surfaces_checked;
    EXPECT_TRUE(d.traversable);
    // The surface under the true centroid is the matched one, at the true height within 2 cm.
    const Eigen::Vector3d c = maps::PolygonCentroid(truth[t].boundary_W);
    EXPECT_EQ(o.result.map.SurfaceAt(c.x(), c.y()), o.match[t]);
    const auto h = o.result.map.HeightAt(c.x(), c.y());
    ASSERT_TRUE(h.has_value());
    EXPECT_NEAR(*h, c.z(), 0.02);
    // One detected surface per true one (no under-segmentation).
    for (std::size_t u = 0; u < t; ++u) {
      if (truth[u].traversable && truth[u].area_m2 > 0.25) {
        EXPECT_NE(o.match[u], o.match[t]) << "merged with " << u;
      }
    }
    matched[o.match[t]] = 1;
  }
  // Obstacle faces (risers, walls) over 0.25 m² are found too, as obstacles, their normal within
  // 0.5°: the thin ones (a 0.1 m riser) by the leftover-voxel pass.
  int obstacles_checked = 0;
  double worst_obstacle_normal = 0.0;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    if (truth[t].traversable || truth[t].area_m2 <= 0.25) continue;
    SCOPED_TRACE("true obstacle " + std::to_string(t));
    ASSERT_GE(o.match[t], 0) << "not found";
    const auto& d = found[o.match[t]];
    EXPECT_FALSE(d.traversable);
    const double err = std::min(AngleDeg(d.n_W, truth[t].n_W), AngleDeg(-d.n_W, truth[t].n_W));
    EXPECT_LE(err, 0.5);
    worst_obstacle_normal = std::max(worst_obstacle_normal, err);
    ++obstacles_checked;
  }
  for (std::size_t t = 0; t < truth.size(); ++t)
    if (o.match[t] >= 0) matched[o.match[t]] = 1;
  double spurious = 0.0;
  for (std::size_t d = 0; d < found.size(); ++d)
    if (!matched[d]) spurious += found[d].area_m2;
  EXPECT_LE(spurious, 0.02 * true_area) << "spurious area " << spurious << " m2 of " << true_area;

  for (const maps::Edge& te : o.scene.truth.edges()) {
    const maps::SurfaceId d1 = o.match[te.surface1], d2 = o.match[te.surface2];
    if (d1 < 0 || d2 < 0 || truth[te.surface1].area_m2 <= 0.25 || truth[te.surface2].area_m2 <= 0.25) continue;
    SCOPED_TRACE("true edge " + std::to_string(te.surface1) + "-" + std::to_string(te.surface2));
    const maps::Edge* best = nullptr;
    double best_err = 1e9;
    for (const maps::Edge& e : o.result.map.edges()) {
      if (!((e.surface1 == d1 && e.surface2 == d2) || (e.surface1 == d2 && e.surface2 == d1))) continue;
      if ((e.shape == maps::EdgeShape::kStep) != (te.shape == maps::EdgeShape::kStep)) continue;
      const double err = std::max(LineDistance(e.a_W, te.a_W, te.b_W), LineDistance(e.b_W, te.a_W, te.b_W));
      if (err < best_err) {
        best_err = err;
        best = &e;
      }
    }
    ASSERT_NE(best, nullptr) << "edge not found";
    EXPECT_LE(best_err, 0.02) << "edge position";
    worst_pos = std::max(worst_pos, best_err);
    worst_dir = std::max(worst_dir, AngleDeg(best->b_W - best->a_W, te.b_W - te.a_W));
    ++edges_checked;
    EXPECT_LE(AngleDeg(best->b_W - best->a_W, te.b_W - te.a_W), 1.0) << "edge direction";
    EXPECT_EQ(best->shape, te.shape);
    if (te.shape == maps::EdgeShape::kStep && std::abs(te.a_W.z() - te.b_W.z()) < 1e-9) {
      EXPECT_NEAR(best->step_height_m, te.step_height_m, 0.01);
    }
  }
  EXPECT_GT(surfaces_checked, 1);
  EXPECT_GE(edges_checked, 1);
  std::printf("%-13s surfaces %d (worst normal %.3f deg), obstacles %d (worst normal %.3f deg), edges %d (worst "
              "position %.1f mm, direction %.3f deg), spurious %.2f %% of %.1f m2\n", GetParam().c_str(), surfaces_checked,
              worst_normal, obstacles_checked, worst_obstacle_normal, edges_checked, 1000.0 * worst_pos, worst_dir,
              100.0 * spurious / true_area, true_area);
}

TEST(TerrainMapFromACloud, SurfaceAtAgreesWithABruteForcePolygonSearch) {
  // The 2.5D index (cells wholly inside skip the polygon test) against testing every polygon.
  const Outcome o = Segmented("two-ramp", 5);
  const maps::TerrainMap& m = o.result.map;
  std::uint64_t state = 12345;
  auto uniform = [&](double a, double b) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return a + (b - a) * static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  int on_ground = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = uniform(m.min_xy().x() - 0.5, m.max_xy().x() + 0.5), y = uniform(m.min_xy().y() - 0.5, m.max_xy().y() + 0.5);
    maps::SurfaceId expect = maps::kNoSurface;
    double best_z = 0.0;
    for (maps::SurfaceId s = 0; s < static_cast<maps::SurfaceId>(m.surfaces().size()); ++s) {
      const auto& sf = m.surfaces()[s];
      if (sf.n_W.z() < m.index_options().min_normal_z || !maps::ContainsXY(sf.boundary_W, x, y)) continue;
      if (expect == maps::kNoSurface || sf.HeightAt(x, y) > best_z) {
        expect = s;
        best_z = sf.HeightAt(x, y);
      }
    }
    ASSERT_EQ(m.SurfaceAt(x, y), expect) << x << " " << y;
    on_ground += expect != maps::kNoSurface;
  }
  EXPECT_GT(on_ground, 10000);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GeneratedSceneAccuracy,
                         ::testing::Values("tab4-a", "tab4-b", "tab4-c", "fig9-front", "fig9-lateral", "fig9-oblique",
                                           "ramp", "ridge", "valley", "step", "two-ramp"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string n = p.param;
                           for (auto& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace slipnav::perception
