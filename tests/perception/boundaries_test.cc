// Boundaries and edge snapping of the pipeline (perception/src/boundary.h, edges.h), against
// closed forms: the areas and cells of raster blobs, and the strips a snapped edge leaves.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "boundary.h"
#include "edges.h"

namespace slipnav::perception::internal {
namespace {

std::vector<Eigen::Vector2i> Block(int x0, int y0, int w, int h) {
  std::vector<Eigen::Vector2i> cells;
  for (int x = x0; x < x0 + w; ++x)
    for (int y = y0; y < y0 + h; ++y) cells.emplace_back(x, y);
  return cells;
}

TEST(Contours, EveryPartOfARegionIsTracedLargestFirst) {
  // Three blocks of one region, too far apart for a closing of 2 cells to join (gaps of 6 and 8
  // cells): 10 × 4, 3 × 3 and 1 × 2 cells, the last under the 4-cell minimum.
  std::vector<Eigen::Vector2i> cells = Block(20, 0, 3, 3);
  const auto big = Block(0, 0, 10, 4), tiny = Block(31, 0, 1, 2);
  cells.insert(cells.end(), big.begin(), big.end());
  cells.insert(cells.end(), tiny.begin(), tiny.end());
  const Contours c = OuterContours(cells, 2, 0.01, 4);
  ASSERT_EQ(c.outer.size(), 2u);
  EXPECT_DOUBLE_EQ(SignedArea(c.outer[0]), 40.0);  // counter-clockwise, cell sides: exact areas
  EXPECT_DOUBLE_EQ(SignedArea(c.outer[1]), 9.0);
  ASSERT_EQ(c.cell_component.size(), cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const int x = cells[k].x();
    EXPECT_EQ(c.cell_component[k], x < 10 ? 0 : x < 30 ? 1 : -1) << "cell " << x << "," << cells[k].y();
  }
  // A gap of 4 cells closes: one part, its contour around both blocks and the gap between.
  const std::vector<Eigen::Vector2i> near = [] {
    auto a = Block(0, 0, 3, 3);
    const auto b = Block(7, 0, 3, 3);
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }();
  const Contours one = OuterContours(near, 2, 0.01, 4);
  ASSERT_EQ(one.outer.size(), 1u);
  EXPECT_DOUBLE_EQ(SignedArea(one.outer[0]), 30.0);
}

// The closing of a set of cells by a square of radius k on an unbounded grid, cell by cell: a
// dilation (any cell of the set within k in x and in y), then an erosion (every cell within k
// dilated); and its 4-connected components, each cell's id.
std::map<std::pair<int, int>, int> ClosedComponents(const std::vector<Eigen::Vector2i>& cells, int k) {
  std::set<std::pair<int, int>> in, dilated, closed;
  for (const auto& c : cells) in.insert({c.x(), c.y()});
  for (const auto& [x, y] : in)
    for (int dx = -k; dx <= k; ++dx)
      for (int dy = -k; dy <= k; ++dy) dilated.insert({x + dx, y + dy});
  for (const auto& [x, y] : dilated) {
    bool all = true;
    for (int dx = -k; dx <= k && all; ++dx)
      for (int dy = -k; dy <= k && all; ++dy) all = dilated.count({x + dx, y + dy}) > 0;
    if (all) closed.insert({x, y});
  }
  std::map<std::pair<int, int>, int> id;
  int next = 0;
  for (const auto& start : closed) {
    if (id.count(start)) continue;
    std::vector<std::pair<int, int>> stack{start};
    id[start] = next;
    while (!stack.empty()) {
      const auto [x, y] = stack.back();
      stack.pop_back();
      for (const auto& n : {std::pair{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}})
        if (closed.count(n) && !id.count(n)) {
          id[n] = next;
          stack.push_back(n);
        }
    }
    ++next;
  }
  return id;
}

// On random scatters of cells, for closings of 0 to 4 cells: two cells share a part exactly where
// they share a component of the closing computed cell by cell (which holds every cell: a closing
// only adds).
TEST(Contours, PartsAreTheComponentsOfTheClosing) {
  std::mt19937 rng(3);
  int joined = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int k = trial % 5, w = 5 + static_cast<int>(rng() % 30), h = 5 + static_cast<int>(rng() % 30);
    const int density = 5 + static_cast<int>(rng() % 60);
    std::vector<Eigen::Vector2i> cells;
    for (int x = 0; x < w; ++x)
      for (int y = 0; y < h; ++y)
        if (static_cast<int>(rng() % 100) < density) cells.emplace_back(x - 7, y + 3);
    if (cells.empty()) continue;
    const Contours c = OuterContours(cells, k, 0.01, 1);
    const auto ref = ClosedComponents(cells, k);
    for (std::size_t a = 0; a < cells.size(); ++a) {
      const auto ra = ref.find({cells[a].x(), cells[a].y()});
      ASSERT_NE(ra, ref.end());
      ASSERT_GE(c.cell_component[a], 0) << "trial " << trial << " cell " << a;
      for (std::size_t b = a + 1; b < cells.size(); b += 7) {
        const auto rb = ref.find({cells[b].x(), cells[b].y()});
        if (rb == ref.end()) continue;
        ASSERT_EQ(c.cell_component[a] == c.cell_component[b], ra->second == rb->second) << "trial " << trial;
        joined += k > 0 && ra->second == rb->second && std::abs(cells[a].x() - cells[b].x()) > 2 * k;
      }
    }
  }
  EXPECT_GT(joined, 1000);  // closings join cells far apart
}

maps::PlanarSurface Strip(double tilt_rad, double y0, double y1) {
  maps::PlanarSurface s;
  s.n_W = Eigen::Vector3d(0.0, -std::sin(tilt_rad), std::cos(tilt_rad));  // rises towards +y
  s.offset_m = 0.0;
  for (const auto& [x, y] : {std::pair{0.0, y0}, {4.0, y0}, {4.0, y1}, {0.0, y1}}) s.boundary_W.emplace_back(x, y, s.HeightAt(x, y));
  s.area_m2 = PolygonArea3D(s.boundary_W);
  return s;
}

// Surfaces 0 and 1 touching along y = 0 for x in [0, 4] m, one border sample per 0.2 m cell
// (surface 1's column 0.1 m north), snapped at 0.2 m cells with a 0.44 m neighbourhood:
// EdgesFromBorders' edges and pairs.
struct SnappedAlongY0 {
  std::vector<maps::Edge> edges;
  std::vector<maps::SurfacePair> pairs;
};
SnappedAlongY0 SnapAlongY0(const std::vector<std::vector<Eigen::Vector2d>>& members,
                           std::vector<maps::PlanarSurface>* surfaces) {
  VoxelGrid g;
  g.size = 0.2;
  PerceptionConfig c;
  c.neighbour_radius_m = 0.44;
  EdgeBorders b;
  Border& br = b.borders[{0, 1}];
  for (double x = 0.1; x < 4.0; x += 0.2) {
    br.mid.emplace_back(x, 0.0);
    br.side_b.emplace_back(x, 0.1);
  }
  b.crowded.assign(2, 0);
  SnappedAlongY0 out;
  std::vector<double> cut_area;
  EdgesFromBorders(b, g, c, members, surfaces, &out.edges, &out.pairs, &cut_area);
  return out;
}

TEST(EdgeSnapping, AStripAlongAnEdgeKeepsItsFarSide) {
  // Level ground and a 5° rise meet along the line y = 0: a 0.3 m strip of the level plane south
  // of it and the rise north of it, each boundary traced a cell (0.2 m) past the line. At 0.2 m
  // cells the snapping reaches 0.74 m from the line, more than the strip is wide: its near side
  // goes to the line and its far side stays (4 m × 0.3 m); the rise's overshoot is cut back to it.
  std::vector<maps::PlanarSurface> surfaces{Strip(0.0, -0.3, 0.2), Strip(5.0 * M_PI / 180.0, -0.2, 2.0)};
  const SnappedAlongY0 r = SnapAlongY0(std::vector<std::vector<Eigen::Vector2d>>(2), &surfaces);
  ASSERT_EQ(r.edges.size(), 1u);
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_NEAR(r.edges[0].a_W.y(), 0.0, 1e-9);
  EXPECT_NEAR(r.edges[0].b_W.y(), 0.0, 1e-9);
  EXPECT_NEAR(surfaces[0].area_m2, 4.0 * 0.3, 1e-9);
  EXPECT_NEAR(surfaces[1].area_m2, 4.0 * 2.0 / std::cos(5.0 * M_PI / 180.0), 1e-9);
  for (const auto& v : surfaces[0].boundary_W) EXPECT_TRUE(std::abs(v.y()) < 1e-9 || std::abs(v.y() + 0.3) < 1e-9) << v.y();
}

TEST(EdgeSnapping, KeepsTheGroundASurfaceObservedBeyondTheEdgeLine) {
  // The same level ground and 5° rise meeting along y = 0, but the level ground's voxels reach
  // past the line (centroids up to y = 0.1, its boundary at y = 0.2): a line from the planes or the
  // border samples can lie inside observed ground. The rise's boundary, traced to y = −0.2 with its
  // voxels from y = 0.3, is cut back to the line (4 m × 2 m); the level ground keeps all of its
  // voxels (4 m × 2.2 m), where cutting it to the line would leave a row of them outside.
  std::vector<maps::PlanarSurface> surfaces{Strip(0.0, -2.0, 0.2), Strip(5.0 * M_PI / 180.0, -0.2, 2.0)};
  std::vector<std::vector<Eigen::Vector2d>> members(2);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) members[j <= 10 ? 0 : 1].emplace_back(0.1 + 0.2 * i, -1.9 + 0.2 * j);  // rows to y = 0.1, from 0.3
  for (auto& m : members)
    std::sort(m.begin(), m.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  ASSERT_EQ(SnapAlongY0(members, &surfaces).edges.size(), 1u);
  EXPECT_NEAR(surfaces[0].area_m2, 4.0 * 2.2, 1e-9);
  EXPECT_NEAR(surfaces[1].area_m2, 4.0 * 2.0 / std::cos(5.0 * M_PI / 180.0), 1e-9);
  for (int k = 0; k < 2; ++k)
    for (const auto& m : members[k]) EXPECT_TRUE(maps::ContainsXY(surfaces[k].boundary_W, m.x(), m.y())) << k << " " << m.transpose();
}

// Strip(tilt, y0, y1) moved by dx along x.
maps::PlanarSurface StripAt(double dx, double tilt_rad, double y0, double y1) {
  maps::PlanarSurface s = Strip(tilt_rad, y0, y1);
  for (auto& v : s.boundary_W) v.x() += dx;
  return s;
}

// Border samples of the pair (a, b) along y = y_m for x in [x0, x0 + 4] m, b's columns 0.1 m north.
void BorderAlong(std::int32_t a, std::int32_t b, double x0, double y_m, EdgeBorders* e) {
  Border& br = e->borders[{a, b}];
  for (double x = x0 + 0.1; x < x0 + 4.0; x += 0.2) {
    br.mid.emplace_back(x, y_m);
    br.side_b.emplace_back(x, y_m + 0.1);
  }
}

struct EdgeRound {
  std::vector<maps::PlanarSurface> surfaces;
  std::vector<maps::Edge> edges;
  std::vector<maps::SurfacePair> pairs;
  std::vector<double> cut_area;
};
EdgeRound Edges(const EdgeBorders& b, std::vector<maps::PlanarSurface> surfaces, EdgeMemo* memo) {
  VoxelGrid g;
  g.size = 0.2;
  PerceptionConfig c;
  c.neighbour_radius_m = 0.44;
  EdgeRound r;
  r.surfaces = std::move(surfaces);
  EdgesFromBorders(b, g, c, std::vector<std::vector<Eigen::Vector2d>>(r.surfaces.size()), &r.surfaces, &r.edges,
                   &r.pairs, &r.cut_area, memo);
  return r;
}

TEST(EdgeSnapping, WhatARoundFoundServesTheNextAsIfComputedAgain) {
  // Level ground (0), a 5° strip (1) and a 10° rise (2) in a row at x in [0, 4] m, and level ground
  // (3) meeting a 5° rise (4) at x in [10, 14] m. Dropping the strip leaves the far pair's
  // edges and snapping as they were: taken from the memo, they are what a call without it gives.
  const double deg = M_PI / 180.0;
  const std::vector<maps::PlanarSurface> before{StripAt(0, 0.0, -2.0, 0.2), StripAt(0, 5 * deg, -0.2, 0.5),
                                                StripAt(0, 10 * deg, 0.1, 2.0), StripAt(10, 0.0, -2.0, 0.2),
                                                StripAt(10, 5 * deg, -0.2, 2.0)};
  EdgeBorders b;
  BorderAlong(0, 1, 0.0, 0.0, &b);
  BorderAlong(1, 2, 0.0, 0.3, &b);
  BorderAlong(3, 4, 10.0, 0.0, &b);
  b.crowded.assign(before.size(), 0);
  EdgeMemo memo;
  const EdgeRound first = Edges(b, before, &memo);
  ASSERT_EQ(first.edges.size(), 3u);
  ASSERT_TRUE(memo.valid);

  const std::vector<std::int32_t> remap{0, -1, 1, 2, 3};
  ASSERT_TRUE(RemapBorders(remap, &b));
  RemapEdgeMemo(remap, before, &memo);
  ASSERT_TRUE(memo.valid);
  ASSERT_EQ(memo.pair, (std::vector<std::pair<std::int32_t, std::int32_t>>{{2, 3}}));
  ASSERT_EQ(memo.found.size(), 1u);
  ASSERT_EQ(memo.found[0].size(), 1u);
  EXPECT_EQ(memo.found[0][0].edge.surface1, 2);
  EXPECT_EQ(memo.found[0][0].edge.surface2, 3);
  const std::vector<maps::PlanarSurface> kept{before[0], before[2], before[3], before[4]};
  const EdgeRound again = Edges(b, kept, &memo);
  const EdgeRound fresh = Edges(b, kept, nullptr);
  ASSERT_EQ(again.edges.size(), 1u);
  ASSERT_EQ(fresh.edges.size(), 1u);
  EXPECT_EQ(again.edges[0].a_W, fresh.edges[0].a_W);
  EXPECT_EQ(again.edges[0].b_W, fresh.edges[0].b_W);
  EXPECT_EQ(again.edges[0].surface1, fresh.edges[0].surface1);
  EXPECT_EQ(again.edges[0].surface2, fresh.edges[0].surface2);
  ASSERT_EQ(again.pairs.size(), fresh.pairs.size());
  EXPECT_EQ(again.cut_area, fresh.cut_area);
  for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(again.surfaces[i].boundary_W, fresh.surfaces[i].boundary_W) << i;
  // The far pair's snapped boundaries are those of the first round.
  EXPECT_EQ(again.surfaces[2].boundary_W, first.surfaces[3].boundary_W);
  EXPECT_EQ(again.surfaces[3].boundary_W, first.surfaces[4].boundary_W);
  EXPECT_NE(again.surfaces[2].boundary_W, before[3].boundary_W);  // it was snapped
}

TEST(EdgeSnapping, ARoundsMemoDoesNotOutliveADroppedRiser) {
  // A step's edge looks for the risers along it: dropping one could change any edge.
  std::vector<maps::PlanarSurface> surfaces{StripAt(0, 0.0, -2.0, 0.2), StripAt(0, 5.0 * M_PI / 180.0, -0.2, 2.0)};
  maps::PlanarSurface riser = StripAt(20, 0.0, 0.0, 1.0);
  riser.n_W = Eigen::Vector3d::UnitY();
  riser.traversable = false;
  surfaces.push_back(riser);
  EdgeBorders b;
  BorderAlong(0, 1, 0.0, 0.0, &b);
  b.crowded.assign(surfaces.size(), 0);
  EdgeMemo memo;
  Edges(b, surfaces, &memo);
  ASSERT_TRUE(memo.valid);
  EdgeMemo kept_memo = memo;
  RemapEdgeMemo({0, 1, -1}, surfaces, &memo);
  EXPECT_FALSE(memo.valid);
  surfaces[2].traversable = true;  // not a riser: the memo stays
  RemapEdgeMemo({0, 1, -1}, surfaces, &kept_memo);
  EXPECT_TRUE(kept_memo.valid);
}

}  // namespace
}  // namespace slipnav::perception::internal
