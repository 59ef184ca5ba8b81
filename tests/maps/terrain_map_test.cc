// The terrain map: queries against the analytic ground truth of the scenes, exact file round trips,
// friction regions, bad files.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>

#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/maps/sim/scenes.h"
#include "slipnav/maps/terrain_map.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::maps {
namespace {

constexpr double kDeg = slip::kPi / 180.0;

TEST(RampScene, QueriesMatchTheAnalyticTerrain) {
  const double slope = 15 * kDeg, length = 2.0;
  const TerrainMap map = MakeRampScene(slope, length);
  ASSERT_EQ(map.surfaces().size(), 3u);
  std::mt19937_64 rng(72);
  std::uniform_real_distribution<double> ux(-4.0, 6.0), uy(-3.0, 3.0);
  const double top = length * std::tan(slope);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = ux(rng), y = uy(rng);
    const SurfaceId id = map.SurfaceAt(x, y);
    const bool on_map = x >= -3.0 && x <= length + 3.0 && std::abs(y) <= 2.0;
    if (!on_map) {
      EXPECT_EQ(id, kNoSurface) << x << " " << y;
      EXPECT_FALSE(map.HeightAt(x, y).has_value());
      continue;
    }
    ++inside;
    const SurfaceId expected = x < 0.0 ? 0 : (x <= length ? 1 : 2);
    const double z = x < 0.0 ? 0.0 : (x <= length ? x * std::tan(slope) : top);
    EXPECT_EQ(id, expected) << x << " " << y;
    ASSERT_TRUE(map.HeightAt(x, y).has_value());
    EXPECT_NEAR(*map.HeightAt(x, y), z, 1e-12);
  }
  EXPECT_GT(inside, 10000);
  // Points exactly on an edge belong to one of its two surfaces, at the same height.
  EXPECT_NE(map.SurfaceAt(0.0, 0.3), kNoSurface);
  EXPECT_NEAR(*map.HeightAt(length, -1.0), top, 1e-12);
  // Non-finite queries are outside the map.
  EXPECT_EQ(map.SurfaceAt(std::nan(""), 0.0), kNoSurface);
  // The batch query equals the single one.
  Eigen::Matrix2Xd pts(2, 3);
  pts << -1.0, 1.0, 3.0, 0.0, 0.5, -0.5;
  std::vector<SurfaceId> ids;
  map.SurfacesAt(pts, &ids);
  EXPECT_EQ(ids, (std::vector<SurfaceId>{0, 1, 2}));
}

TEST(RampScene, EdgesCrossedMatchTheAnalyticEdges) {
  const double length = 2.0;
  const TerrainMap map = MakeRampScene(10 * kDeg, length);
  std::mt19937_64 rng(73);
  std::uniform_real_distribution<double> ux(-4.0, 6.0), uy(-2.5, 2.5);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    std::vector<EdgeId> got = map.EdgesCrossed(a, b);
    std::sort(got.begin(), got.end());
    // Brute force: edge k at x = x_k, |y| ≤ 2.
    std::vector<EdgeId> want;
    for (EdgeId k : {0, 1}) {
      const double xk = k == 0 ? 0.0 : length;
      if ((a.x() - xk) * (b.x() - xk) > 0.0 || a.x() == b.x()) continue;
      const double t = (xk - a.x()) / (b.x() - a.x());
      if (std::abs(a.y() + t * (b.y() - a.y())) <= 2.0) want.push_back(k);
    }
    EXPECT_EQ(got, want) << a.transpose() << " -> " << b.transpose();
  }
}

TEST(TwoPlaneScenes, Tab4ObstaclesHaveTheirAnglesAndExactGeometry) {
  for (char which : {'A', 'B', 'C'}) {
    const TwoPlaneScene sc = Tab4Scene(which);
    const TerrainMap map = MakeTwoPlaneScene(sc);
    ASSERT_EQ(map.surfaces().size(), 2u) << which;
    ASSERT_EQ(map.edges().size(), 1u);
    for (int s = 0; s < 2; ++s) {
      const PlanarSurface& surf = map.surfaces()[s];
      const slip::Attitude want = s == 0 ? sc.s1 : sc.s2;
      const slip::Attitude got = slip::AttitudeFromNormal(surf.n_W);  // heading +Xw: the frame W itself
      EXPECT_NEAR(got.roll_rad, want.roll_rad, 1e-12) << which << s;
      EXPECT_NEAR(got.pitch_rad, want.pitch_rad, 1e-12) << which << s;
      for (const auto& p : surf.boundary_W) EXPECT_NEAR(surf.n_W.dot(p) + surf.offset_m, 0.0, 1e-12);
      EXPECT_DOUBLE_EQ(surf.mu_s, s == 0 ? sc.mu_s1 : sc.mu_s2);
    }
    // The XY footprints tile the rectangle.
    const double tiled = map.surfaces()[0].area_m2 * map.surfaces()[0].n_W.z() +
                         map.surfaces()[1].area_m2 * map.surfaces()[1].n_W.z();
    EXPECT_NEAR(tiled, 4.0 * sc.half_length_m * sc.half_width_m, 1e-9) << which;
    const Edge& e = map.edges()[0];
    for (const Eigen::Vector3d& p : {e.a_W, e.b_W}) {
      const double z1 = map.surfaces()[0].HeightAt(p.x(), p.y()), z2 = map.surfaces()[1].HeightAt(p.x(), p.y());
      EXPECT_NEAR(z1 - z2, sc.step_m, 1e-12) << which;  // the planes meet, or step by step_m
    }
    EXPECT_NEAR(e.dihedral_rad, std::acos(map.surfaces()[0].n_W.dot(map.surfaces()[1].n_W)), 1e-12);
    // S2 is ahead (front crossing) or to the right (lateral).
    const Eigen::Vector2d probe = sc.lateral ? Eigen::Vector2d(0.0, -1.0) : Eigen::Vector2d(1.0, 0.0);
    EXPECT_EQ(map.SurfaceAt(probe.x(), probe.y()), 1) << which;
    EXPECT_EQ(map.SurfaceAt(-probe.x(), -probe.y()), 0) << which;
  }
  // A is convex along the crossing (slip-model.md §13.1 worked example: Δσ = −0.2579); C is a step.
  EXPECT_EQ(MakeTwoPlaneScene(Tab4Scene('A')).edges()[0].shape, EdgeShape::kConvex);
  EXPECT_EQ(MakeTwoPlaneScene(Tab4Scene('C')).edges()[0].shape, EdgeShape::kStep);
  EXPECT_THROW(Tab4Scene('D'), std::invalid_argument);
}

TEST(TerrainJson, RoundTripIsExact) {
  std::vector<TerrainMap> maps = {MakeRampScene(17 * kDeg, 1.3), MakeTwoPlaneScene(Tab4Scene('A')),
                                  MakeTwoPlaneScene(Tab4Scene('C'))};
  for (const TerrainMap& m : maps) {
    const std::string text = io::TerrainMapToJson(m);
    const TerrainMap back = io::TerrainMapFromJson(text, "round trip");
    EXPECT_EQ(io::TerrainMapToJson(back), text);
    ASSERT_EQ(back.surfaces().size(), m.surfaces().size());
    for (size_t i = 0; i < m.surfaces().size(); ++i) {
      EXPECT_EQ(back.surfaces()[i].n_W, m.surfaces()[i].n_W);  // bit for bit
      EXPECT_EQ(back.surfaces()[i].offset_m, m.surfaces()[i].offset_m);
      EXPECT_EQ(back.surfaces()[i].boundary_W, m.surfaces()[i].boundary_W);
    }
    EXPECT_EQ(back.edges()[0].a_W, m.edges()[0].a_W);
    EXPECT_EQ(back.edges()[0].shape, m.edges()[0].shape);
    EXPECT_EQ(back.SurfaceAt(0.7, 0.2), m.SurfaceAt(0.7, 0.2));
  }
}

void ExpectBadFile(const std::string& text, const std::string& fragment) {
  try {
    (void)io::TerrainMapFromJson(text, "bad.json");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.json"), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(TerrainJson, BadFilesNameTheField) {
  const nlohmann::json ok = nlohmann::json::parse(io::TerrainMapToJson(MakeRampScene(10 * kDeg, 1.0)));
  auto edit = [&](const std::function<void(nlohmann::json&)>& f) {
    nlohmann::json j = ok;
    f(j);
    return j.dump();
  };
  ExpectBadFile("{", "malformed JSON");
  ExpectBadFile("[]", "must be an object");
  ExpectBadFile(edit([](auto& j) { j["format"] = "slipnav-terrain/9"; }), "format");
  ExpectBadFile(edit([](auto& j) { j["surfaces"][0]["offset"] = j["surfaces"][0]["offset_m"]; }),
                "surfaces[0].offset: unknown key");
  ExpectBadFile(edit([](auto& j) { j["surfaces"][0].erase("offset_m"); }), "surfaces[0].offset_m: missing");
  ExpectBadFile(edit([](auto& j) { j["surfaces"][1]["mu_s"] = "high"; }), "surfaces[1].mu_s");
  ExpectBadFile(edit([](auto& j) { j["edges"][0]["shape"] = "wavy"; }), "edges[0].shape");
  ExpectBadFile(edit([](auto& j) { j["surfaces"][0]["normal"] = {0.0, 0.0, 2.0}; }), "unit vector");
  ExpectBadFile(edit([](auto& j) { j["surfaces"][0]["boundary_m"][1] = {1.0, 2.0}; }), "boundary_m[1]");
  ExpectBadFile(edit([](auto& j) { j["edges"][0]["surfaces"] = {0, 7}; }), "out of range");
  EXPECT_THROW(io::LoadTerrainMap("/nonexistent/terrain.json"), std::runtime_error);
}

TEST(Friction, RegionsOverrideTheDefault) {
  TerrainMap map = MakeRampScene(10 * kDeg, 2.0);
  const FrictionLabels labels = io::FrictionLabelsFromJson(R"({
    "format": "slipnav-friction/1", "default_mu_s": 0.7,
    "regions": [
      {"name": "wet ramp", "mu_s": 0.3, "polygon_m": [[0.2, -5], [1.8, -5], [1.8, 5], [0.2, 5]]},
      {"name": "gravel", "mu_s": 0.45, "polygon_m": [[2.5, -5], [9, -5], [9, 5]]},
      {"name": "ice on the gravel", "mu_s": 0.1, "polygon_m": [[3, -1], [4, -1], [4, 1], [3, 1]]}
    ]})");
  map.ApplyFriction(labels.default_mu_s, labels.regions);
  EXPECT_DOUBLE_EQ(map.surfaces()[0].mu_s, 0.7);  // centroid (−1.5, 0): no region
  EXPECT_DOUBLE_EQ(map.surfaces()[1].mu_s, 0.3);  // centroid (1, 0)
  EXPECT_DOUBLE_EQ(map.surfaces()[2].mu_s, 0.1);  // centroid (3.5, 0): the later region wins
  EXPECT_THROW(io::FrictionLabelsFromJson(R"({"format": "slipnav-friction/1", "default_mu_s": 0})"),
               std::runtime_error);
  EXPECT_THROW(io::FrictionLabelsFromJson(
                   R"({"format": "slipnav-friction/1", "default_mu_s": 0.5, "regions": [{"mu_s": 0.2, "polygon_m": [[0, 0], [1, 1]]}]})"),
               std::runtime_error);
}

TEST(TerrainMap, RejectsMalformedSurfaces) {
  PlanarSurface s;
  s.boundary_W = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(TerrainMap({s}, {}, {}), std::invalid_argument);  // two boundary points
  s.boundary_W.push_back({1, 1, 0});
  s.n_W = {0, 0, -1};
  EXPECT_THROW(TerrainMap({s}, {}, {}), std::invalid_argument);  // normal pointing down
  s.n_W = {0, 0, 1};
  EXPECT_NO_THROW(TerrainMap({s}, {}, {}));
  EXPECT_THROW(TerrainMap({s}, {}, {}, IndexOptions{1e-6, 0.2}), std::invalid_argument);  // grid too fine
  Edge e;
  e.surface1 = 0;
  e.surface2 = 3;
  EXPECT_THROW(TerrainMap({s}, {e}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace slipnav::maps

namespace slipnav::maps {
namespace {

// The 2.5D index is bounded (10^7 cells): a map whose extent over its resolution asks for more is
// refused with a message, not built into a gigabyte of cell lists (found by fuzzing).
TEST(TerrainMapIndex, AnIndexAboveTenMillionCellsIsRefused) {
  EXPECT_NO_THROW(MakeRampScene(0.1, 100.0, 0.6, IndexOptions{0.05, 0.2}));
  try {
    MakeRampScene(0.1, 10000.0, 0.6, IndexOptions{0.05, 0.2});
    ADD_FAILURE() << "a 10 km ramp at 5 cm was indexed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution_m too fine"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slipnav::maps

namespace slipnav::maps {
namespace {

TEST(Polygons, NearTheBoundaryIsTheDistanceTest) {
  // A unit square: the centre is 0.5 from every side; outside, (1.3, 0.5) is 0.3 from x = 1.
  const std::vector<Eigen::Vector3d> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_TRUE(NearBoundaryXY(square, 0.5, 0.5, 0.5));
  EXPECT_FALSE(NearBoundaryXY(square, 0.5, 0.5, 0.4999));
  EXPECT_TRUE(NearBoundaryXY(square, 1.3, 0.5, 0.3 + 1e-12));
  EXPECT_FALSE(NearBoundaryXY(square, 1.3, 0.5, 0.29));
  // Random star-shaped polygons and points: the same answer as the distance, also at points placed
  // at the distance d itself.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int near = 0, far = 0;
  for (int k = 0; k < 300; ++k) {
    std::vector<Eigen::Vector3d> poly;
    const int n = 3 + static_cast<int>(u(rng) * 40);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * slip::kPi * i / n, r = 0.5 + 2.0 * u(rng);
      poly.emplace_back(100.0 + r * std::cos(a), -50.0 + r * std::sin(a), u(rng));
    }
    for (int q = 0; q < 50; ++q) {
      const double x = 100.0 + 6.0 * u(rng) - 3.0, y = -50.0 + 6.0 * u(rng) - 3.0;
      const double dist = DistanceToBoundaryXY(poly, x, y);
      for (const double d : {0.05, 0.3, dist, std::nextafter(dist, 0.0)}) {
        const bool expected = dist <= d;
        ASSERT_EQ(NearBoundaryXY(poly, x, y, d), expected) << k << " " << q << " d " << d;
        (expected ? near : far) += 1;
      }
    }
  }
  EXPECT_GT(near, 15000);
  EXPECT_GT(far, 15000);
}

}  // namespace
}  // namespace slipnav::maps

namespace slipnav::maps {
namespace {

// A map rebuilt in place (a stream's map, every scan) answers as a new one, and a bad rebuild
// leaves it empty.
TEST(TerrainMap, AssignedInPlaceIsTheNewMap) {
  TerrainMap map = MakeRampScene(15 * kDeg, 2.0);
  const TerrainMap other = MakeRampScene(8 * kDeg, 3.0, 0.4, IndexOptions{0.1, 0.2});
  map.Assign(other.surfaces(), other.edges(), other.pairs(), other.index_options(), Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(map.surfaces().size(), other.surfaces().size());
  EXPECT_EQ(map.frame_origin_m(), Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(map.min_xy(), other.min_xy());
  EXPECT_EQ(map.max_xy(), other.max_xy());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-5.0, 8.0), uy(-3.0, 3.0);
  for (int i = 0; i < 5000; ++i) {
    const double x = ux(rng), y = uy(rng);
    ASSERT_EQ(map.SurfaceAt(x, y), other.SurfaceAt(x, y)) << x << " " << y;
    EXPECT_EQ(map.HeightAt(x, y), other.HeightAt(x, y));
    const Eigen::Vector2d a(x, y), b(ux(rng), uy(rng));
    auto e1 = map.EdgesCrossed(a, b), e2 = other.EdgesCrossed(a, b);
    std::sort(e1.begin(), e1.end());
    std::sort(e2.begin(), e2.end());
    EXPECT_EQ(e1, e2);
  }
  map.Clear();
  EXPECT_TRUE(map.surfaces().empty());
  EXPECT_EQ(map.SurfaceAt(0.5, 0.0), kNoSurface);
  PlanarSurface bad;
  bad.boundary_W = {{0, 0, 0}, {1, 0, 0}};
  map = MakeRampScene(15 * kDeg, 2.0);
  EXPECT_THROW(map.Assign({bad}, {}, {}), std::invalid_argument);
  EXPECT_TRUE(map.surfaces().empty());
  EXPECT_EQ(map.SurfaceAt(0.5, 0.0), kNoSurface);
}

}  // namespace
}  // namespace slipnav::maps

namespace slipnav::maps {
namespace {

// Two small squares 360 m apart (a scan's road and a far stray return): the index spans the
// whole extent but lists only the tiles they touch; every query still finds the right one.
TEST(TerrainMapIndex, FarApartSurfacesAreFoundAndTheEmptyExtentBetweenIsNoSurface) {
  const auto square = [](double x, double y, double z) {
    PlanarSurface s;
    s.n_W = {0, 0, 1};
    s.offset_m = -z;
    s.boundary_W = {{x, y, z}, {x + 1.3, y, z}, {x + 1.3, y + 0.9, z}, {x, y + 0.9, z}};
    return s;
  };
  const TerrainMap map({square(0.0, 0.0, 0.0), square(300.0, 200.0, 2.0)}, {}, {}, IndexOptions{0.1, 0.2});  // 6 M cells
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> near(-0.5, 1.8), far(-10.0, 310.0);
  for (int i = 0; i < 20000; ++i) {
    const bool first = i % 3 == 0, second = i % 3 == 1;
    const double x = first ? near(rng) : second ? 300.0 + near(rng) : far(rng);
    const double y = first ? near(rng) : second ? 200.0 + near(rng) : far(rng) * 200.0 / 310.0;
    const bool in1 = x >= 0.0 && x <= 1.3 && y >= 0.0 && y <= 0.9;
    const bool in2 = x >= 300.0 && x <= 301.3 && y >= 200.0 && y <= 200.9;
    const double off = std::min({std::abs(x), std::abs(x - 1.3), std::abs(y), std::abs(y - 0.9), std::abs(x - 300.0),
                                 std::abs(x - 301.3), std::abs(y - 200.0), std::abs(y - 200.9)});
    if (off < 1e-9) continue;  // on a side: either answer
    ASSERT_EQ(map.SurfaceAt(x, y), in1 ? 0 : in2 ? 1 : kNoSurface) << x << " " << y;
    if (in2) {
      EXPECT_EQ(map.HeightAt(x, y), 2.0);
    }
  }
}

}  // namespace
}  // namespace slipnav::maps

namespace slipnav::maps {
namespace {

// Hundreds of overlapping tilted squares and short edges, indexed on 1, 2 and 3 threads: every
// query is the highest surface whose boundary holds the point, found by testing every surface,
// and every segment crosses the edges found by testing every edge.
TEST(TerrainMap, TheIndexOnAnyThreadCountFindsTheHighestSurfaceOverEachPoint) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uc(0.0, 20.0), uh(0.3, 1.5), ut(-0.3, 0.3), uz(-1.0, 1.0);
  std::vector<PlanarSurface> surfaces;
  for (int k = 0; k < 300; ++k) {
    PlanarSurface s;
    s.n_W = Eigen::Vector3d(ut(rng), ut(rng), 1.0).normalized();
    s.offset_m = uz(rng);
    const double cx = uc(rng), cy = uc(rng), h = uh(rng);
    for (const auto& [x, y] : {std::pair{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}})
      s.boundary_W.emplace_back(x, y, s.HeightAt(x, y));
    surfaces.push_back(s);
  }
  // And, among them, a large concave surface below the others (a star 60 m across: 360 k cells of
  // the index, most of them wholly inside it, found by the scanlines through its rows).
  PlanarSurface star;
  star.n_W = Eigen::Vector3d(0.02, -0.01, 1.0).normalized();
  star.offset_m = 2.0;
  for (int k = 0; k < 16; ++k) {
    const double a = k * M_PI / 8.0, radius = k % 2 == 0 ? 30.0 : 12.0;
    const double x = 10.0 + radius * std::cos(a), y = 10.0 + radius * std::sin(a);
    star.boundary_W.emplace_back(x, y, star.HeightAt(x, y));
  }
  surfaces.insert(surfaces.begin() + 150, star);
  std::vector<Edge> edges;  // and short edges between them, anywhere
  std::uniform_real_distribution<double> ud(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    Edge e;
    e.a_W = Eigen::Vector3d(uc(rng), uc(rng), 0.0);
    e.b_W = e.a_W + Eigen::Vector3d(ud(rng), ud(rng), 0.0);
    e.surface1 = k;
    e.surface2 = k + 1;
    edges.push_back(e);
  }
  const TerrainMap one(surfaces, edges, {}, IndexOptions{0.1, 0.2});
  TerrainMap two, three;
  two.Assign(surfaces, edges, {}, IndexOptions{0.1, 0.2}, Eigen::Vector3d::Zero(), 2);
  three.Assign(surfaces, edges, {}, IndexOptions{0.1, 0.2}, Eigen::Vector3d::Zero(), 3);
  std::uniform_real_distribution<double> uq(-2.0, 22.0);
  int covered = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = uq(rng), y = uq(rng);
    SurfaceId expected = kNoSurface;
    for (SurfaceId id = 0; id < static_cast<SurfaceId>(surfaces.size()); ++id)
      if (ContainsXY(surfaces[id].boundary_W, x, y) &&
          (expected == kNoSurface || surfaces[id].HeightAt(x, y) > surfaces[expected].HeightAt(x, y)))
        expected = id;
    covered += expected != kNoSurface;
    ASSERT_EQ(one.SurfaceAt(x, y), expected) << x << " " << y;
    ASSERT_EQ(two.SurfaceAt(x, y), expected) << x << " " << y;
    ASSERT_EQ(three.SurfaceAt(x, y), expected) << x << " " << y;
  }
  EXPECT_GT(covered, 10000);
  // Segments: the edges whose XY projection they cross properly (each end strictly on either side
  // of the other's line), every edge tested.
  const auto side = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
    return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
  };
  int crossings = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d a(uq(rng), uq(rng)), b = a + Eigen::Vector2d(ud(rng), ud(rng));
    std::vector<EdgeId> expected;
    for (EdgeId id = 0; id < static_cast<EdgeId>(edges.size()); ++id) {
      const Eigen::Vector2d p = edges[id].a_W.head<2>(), q = edges[id].b_W.head<2>();
      if (side(a, b, p) * side(a, b, q) < 0.0 && side(p, q, a) * side(p, q, b) < 0.0) expected.push_back(id);
    }
    crossings += static_cast<int>(expected.size());
    for (const TerrainMap* map : std::vector<const TerrainMap*>{&one, &two, &three}) {
      std::vector<EdgeId> found = map->EdgesCrossed(a, b);
      std::sort(found.begin(), found.end());
      ASSERT_EQ(found, expected) << a.transpose() << " -> " << b.transpose();
    }
  }
  EXPECT_GT(crossings, 200);
}

}  // namespace
}  // namespace slipnav::maps
