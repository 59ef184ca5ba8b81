// The voxel grid every stage shares (perception/src/voxel_grid.h): its voxels and point moments
// against sums over the points themselves, and the same grid whether the sort runs over the whole
// cloud at once or slab by slab.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "regions.h"
#include "voxel_grid.h"

namespace slipnav::perception::internal {
namespace {

struct Sums {
  int n{0};
  Eigen::Vector3d s{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d ss{Eigen::Matrix3d::Zero()};
  double mu{0.0};
};

TEST(VoxelGrid, MomentsAreTheSumsOfEachVoxelsPointsInAnySlabs) {
  // 60 k points over a 20 m × 3 m strip (a few per voxel, some cropped), with friction.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> ux(-10.0f, 10.0f), uy(-1.5f, 1.5f), uz(0.0f, 0.4f), um(0.3f, 0.9f);
  std::vector<Eigen::Vector3f> pts(60000);
  std::vector<float> mu(pts.size());
  BigVector<char> keep(pts.size(), 1);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i] = {ux(rng), uy(rng), uz(rng)};
    mu[i] = um(rng);
    keep[i] = i % 7 != 3;
  }
  const double size = 0.1;
  VoxelGrid whole, slabs, slabs3, parts2, parts3;
  BuildVoxelGrid(pts, keep, mu, size, &whole);
  BuildVoxelGrid(pts, keep, mu, size, &slabs, 1000);  // about 60 slabs of a few x rows each
  BuildVoxelGrid(pts, keep, mu, size, &slabs3, 1000, 3);  // the same slabs, their points placed on threads
  BuildVoxelGrid(pts, keep, mu, size, &parts2, kSlabPoints, 2);  // one slab, sorted in parts on threads
  BuildVoxelGrid(pts, keep, mu, size, &parts3, kSlabPoints, 3);

  // The oracle: each kept point's voxel from its coordinates, sums in a std::map.
  std::map<std::tuple<int, int, int>, Sums> truth;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!keep[i]) continue;
    const Eigen::Vector3d p = pts[i].cast<double>() - whole.origin;
    Sums& t = truth[{static_cast<int>(p.x() / size), static_cast<int>(p.y() / size), static_cast<int>(p.z() / size)}];
    ++t.n;
    t.s += p;
    t.ss += p * p.transpose();
    t.mu += mu[i];
  }
  ASSERT_EQ(whole.Size(), truth.size());
  std::size_t v = 0;
  for (const auto& [key, t] : truth) {  // std::map's order is the grid's (ix, iy, iz) order
    ASSERT_EQ(whole.ijk[v], Eigen::Vector3i(std::get<0>(key), std::get<1>(key), std::get<2>(key))) << v;
    // Stored about the voxel's centre in floats: the sums and the scatter about the mean (what a
    // plane fit reads) within a few roundings of float (2^-24) of sums that are each under
    // n · (size/2)² — 10⁻⁹ m² a point for these 0.1 m voxels, 10⁻¹² relative to the coordinates.
    const Moments m = whole.MomentsOf(v);
    EXPECT_EQ(m.n, t.n);
    EXPECT_LT((m.s - t.s).norm(), 1e-6 * t.n);
    EXPECT_LT((m.SecondMoment() - t.ss).norm(), 1e-5 * t.n);
    const Eigen::Matrix3d scatter = t.ss - t.s * t.s.transpose() / t.n;
    EXPECT_LT((m.Scatter() - scatter).norm(), 4.0 * 0x1p-24 * t.n * size * size);
    EXPECT_NEAR(m.mu_sum, t.mu, 1e-5 * t.n);
    EXPECT_EQ(m.mu_n, t.n);
    ++v;
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!keep[i]) {
      EXPECT_EQ(whole.point_voxel[i], -1);
      continue;
    }
    const Eigen::Vector3d c = whole.WorldCentroid(whole.point_voxel[i]);
    EXPECT_LT((c - pts[i].cast<double>()).cwiseAbs().maxCoeff(), size);  // its voxel's centroid is near
  }

  // Slab by slab, or in parts on two and three threads: the same grid, bit for bit.
  for (const VoxelGrid* other : {&slabs, &slabs3, &parts2, &parts3}) {
    ASSERT_EQ(other->Size(), whole.Size());
    EXPECT_TRUE(other->origin == whole.origin);
    for (std::size_t u = 0; u < whole.Size(); ++u) {
      ASSERT_EQ(other->ijk[u], whole.ijk[u]);
      ASSERT_EQ(other->voxel_moments[u].n, whole.voxel_moments[u].n);
      ASSERT_TRUE(other->voxel_moments[u].s == whole.voxel_moments[u].s);
      ASSERT_TRUE(other->voxel_moments[u].ss == whole.voxel_moments[u].ss);
      ASSERT_EQ(other->mu_sum[u], whole.mu_sum[u]);
    }
    EXPECT_TRUE(other->point_voxel == whole.point_voxel);
    EXPECT_TRUE(other->column_first == whole.column_first);
  }
}

TEST(VoxelGrid, WithoutAFrictionFieldNoFrictionSumsAreKept) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 1000; ++i) pts.emplace_back(0.01f * static_cast<float>(i), 0.0f, 0.0f);
  VoxelGrid g;
  BuildVoxelGrid(pts, BigVector<char>(pts.size(), 1), {}, 0.1, &g);
  EXPECT_TRUE(g.mu_sum.empty());
  const Moments m = g.MomentsOf(0);
  EXPECT_EQ(m.mu_n, 0.0);
  EXPECT_EQ(m.mu_sum, 0.0);
  EXPECT_EQ(sizeof(VoxelMoments), 40u);  // the grid's largest per-voxel array, 96 B as Moments
}

}  // namespace
}  // namespace slipnav::perception::internal

namespace slipnav::perception::internal {
namespace {

// A grid of about 100 k voxels: a wavy ground with walls and gaps, several voxels per column.
VoxelGrid WavyGrid(double size) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> ux(0.0f, 40.0f), uy(0.0f, 30.0f), un(-0.03f, 0.03f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 200000; ++i) {
    const float x = ux(rng), y = uy(rng);
    if (std::fmod(x, 7.0f) < 0.6f) continue;  // gaps between strips
    pts.emplace_back(x, y, 0.3f * std::sin(0.4f * x) * std::cos(0.3f * y) + un(rng));
    if (std::fmod(y, 9.0f) < 0.2f) pts.emplace_back(x, y, 0.5f + std::fmod(x * 13.0f, 1.0f));  // walls
  }
  const BigVector<char> keep(pts.size(), 1);
  VoxelGrid g;
  BuildVoxelGrid(pts, keep, {}, size, &g);
  return g;
}

TEST(VoxelGrid, NeighbourListsAreEveryVoxelWithinTheRadiusInOrderOnAnyThreadCount) {
  VoxelGrid g = WavyGrid(0.05);
  ASSERT_GT(g.Size(), 65536u);  // enough voxels to be split over threads
  const double radius = 0.11;
  BuildNeighbours(radius, 1, &g);
  // The oracle: every voxel within the radius (centre to centre, in cells), by dx, dy, dz.
  const double r2 = (radius / g.size) * (radius / g.size) + 1e-9;
  std::map<std::tuple<int, int, int>, std::int32_t> at;
  for (std::size_t v = 0; v < g.Size(); ++v) at[{g.ijk[v].x(), g.ijk[v].y(), g.ijk[v].z()}] = static_cast<std::int32_t>(v);
  for (std::size_t v = 0; v < g.Size(); v += 37) {
    std::vector<std::int32_t> truth;
    const Eigen::Vector3i k = g.ijk[v];
    for (int dx = -3; dx <= 3; ++dx)
      for (int dy = -3; dy <= 3; ++dy)
        for (int dz = -3; dz <= 3; ++dz) {
          if ((dx == 0 && dy == 0 && dz == 0) || dx * dx + dy * dy + dz * dz > r2) continue;
          const auto it = at.find({k.x() + dx, k.y() + dy, k.z() + dz});
          if (it != at.end()) truth.push_back(it->second);
        }
    const std::vector<std::int32_t> got(g.nb.begin() + g.nb_start[v], g.nb.begin() + g.nb_start[v + 1]);
    ASSERT_EQ(got, truth) << "voxel " << v;
  }
  for (const int threads : {2, 3, 8}) {
    VoxelGrid h = g;
    BuildNeighbours(radius, threads, &h);
    EXPECT_TRUE(h.nb_start == g.nb_start) << threads << " threads";
    EXPECT_TRUE(h.nb == g.nb) << threads << " threads";
  }
}

// With a stop, the lists count the voxels with few neighbours or points as they go: a grid with
// no more of them than the stop allows gets its whole lists and the count of them (counted here
// from the lists built without a stop), one with a single voxel more is refused, on any threads.
TEST(VoxelGrid, NeighbourListsStopOnceMoreVoxelsThanAllowedHaveFewNeighbours) {
  VoxelGrid g = WavyGrid(0.05);
  const double radius = 0.11;
  BuildNeighbours(radius, 1, &g);
  const int min_neighbours = 3, min_points = 1;
  std::size_t few = 0;
  for (std::size_t v = 0; v < g.Size(); ++v)
    few += g.nb_start[v + 1] - g.nb_start[v] < min_neighbours || g.Points(v) < min_points;
  ASSERT_GT(few, g.Size() / 20);
  ASSERT_LT(few, g.Size() / 2);
  for (const int threads : {1, 2, 3}) {
    SCOPED_TRACE(threads);
    VoxelGrid h = g;
    SparseStop enough{min_neighbours, min_points, few};
    EXPECT_TRUE(BuildNeighbours(radius, threads, &h, &enough));
    EXPECT_EQ(enough.count.load(), few);
    EXPECT_TRUE(h.nb_start == g.nb_start);
    EXPECT_TRUE(h.nb == g.nb);
    SparseStop one_less{min_neighbours, min_points, few - 1};
    EXPECT_FALSE(BuildNeighbours(radius, threads, &h, &one_less));
  }
}

TEST(VoxelGrid, TheBlockAroundAVoxelIsItsTwentySixNeighboursAndItselfInFindOrder) {
  const VoxelGrid g = WavyGrid(0.1);
  for (std::size_t v = 0; v < g.Size(); v += 11) {
    const Eigen::Vector3i k = g.ijk[v];
    std::vector<std::int32_t> truth, got;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          if (const std::int32_t u = g.Find(k.x() + dx, k.y() + dy, k.z() + dz); u >= 0) truth.push_back(u);
    g.ForEachInBlock(k.x(), k.y(), k.z(), [&](std::int32_t u) { got.push_back(u); });
    ASSERT_EQ(got, truth) << "voxel " << v;
  }
}

// The unlabelled components (the thin obstacles' and the rough ground's candidates), searched
// through the neighbour lists, are those searched through the grid's blocks, voxel for voxel in
// the same order, with most voxels labelled or outliers at random (small, scattered components)
// and with few (large ones); lists that cannot hold the blocks are not used.
TEST(Regions, UnlabelledComponentsThroughTheListsAreThoseThroughTheBlocks) {
  VoxelGrid g = WavyGrid(0.05);
  PerceptionConfig c;
  c.neighbour_radius_m = 0.11;  // 2.2 cells
  BuildNeighbours(c.neighbour_radius_m, 2, &g);
  ASSERT_TRUE(ListsHoldTheBlocks(g, c));
  std::mt19937 rng(5);
  for (const int taken_percent : {80, 5}) {
    SCOPED_TRACE(taken_percent);
    Regions r;
    r.label.resize(g.Size());
    r.outlier.resize(g.Size());
    for (std::size_t v = 0; v < g.Size(); ++v) {
      r.label[v] = static_cast<int>(rng() % 100) < taken_percent ? 0 : -1;
      r.outlier[v] = rng() % 20 == 0;
    }
    BigVector<char> seen_lists(g.Size(), 0), seen_blocks(g.Size(), 0);
    std::vector<std::int32_t> by_lists, by_blocks, queue;
    std::size_t components = 0, largest = 0;
    for (std::size_t v0 = 0; v0 < g.Size(); ++v0) {
      if (r.label[v0] >= 0 || r.outlier[v0] || seen_blocks[v0]) continue;
      ASSERT_FALSE(seen_lists[v0]);
      UnlabelledComponent(g, r, static_cast<std::int32_t>(v0), true, &seen_lists, &by_lists, &queue);
      UnlabelledComponent(g, r, static_cast<std::int32_t>(v0), false, &seen_blocks, &by_blocks, &queue);
      ASSERT_EQ(by_lists, by_blocks) << "from voxel " << v0;
      ++components;
      largest = std::max(largest, by_blocks.size());
    }
    EXPECT_GT(components, 100u);
    EXPECT_GT(largest, taken_percent > 50 ? 5u : 200u);
  }
  c.neighbour_radius_m = 0.08;  // 1.6 cells: the lists miss the blocks' corners
  EXPECT_FALSE(ListsHoldTheBlocks(g, c));
}

// The pairs of touching regions (what the merges test) against the voxels within the neighbour
// radius of each other found cell by cell: regions of 7 × 5 columns with a tenth of the voxels in
// none, found on threads and in one pass over the voxels alike.
TEST(Regions, TouchingPairsAreTheNeighbouringVoxelsOfEachTwoRegions) {
  VoxelGrid g = WavyGrid(0.1);
  const double radius = 0.25;  // 2.5 cells: no lattice distance on it
  BuildNeighbours(radius, 2, &g);
  Regions r;
  std::mt19937 rng(8);
  r.label.resize(g.Size());
  std::int32_t most = -1;
  for (std::size_t v = 0; v < g.Size(); ++v) {
    const Eigen::Vector3i k = g.ijk[v];
    r.label[v] = rng() % 10 == 0 ? -1 : (k.x() / 7) * 1000 + k.y() / 5 + 500;
    most = std::max(most, r.label[v]);
  }
  r.plane.assign(static_cast<std::size_t>(most) + 1, PlaneFit{});
  std::map<std::pair<std::int32_t, std::int32_t>, int> truth;
  std::map<std::tuple<int, int, int>, std::int32_t> at;
  for (std::size_t v = 0; v < g.Size(); ++v) at[{g.ijk[v].x(), g.ijk[v].y(), g.ijk[v].z()}] = static_cast<std::int32_t>(v);
  for (std::size_t v = 0; v < g.Size(); ++v) {
    const Eigen::Vector3i k = g.ijk[v];
    for (int dx = -2; dx <= 2; ++dx)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dz = -2; dz <= 2; ++dz) {
          if (dx * dx + dy * dy + dz * dz > 6.25) continue;
          const auto it = at.find({k.x() + dx, k.y() + dy, k.z() + dz});
          if (it == at.end()) continue;
          const std::int32_t a = r.label[v], b = r.label[it->second];
          if (a >= 0 && b > a) ++truth[{a, b}];
        }
  }
  std::vector<RegionTouch> expected;
  for (const auto& [ab, links] : truth) expected.push_back({ab.first, ab.second, links});
  ASSERT_GT(expected.size(), 100u);
  EXPECT_TRUE(TouchingRegions(g, r, 1, false) == expected);
  for (const int threads : {1, 2, 3}) EXPECT_TRUE(TouchingRegions(g, r, threads, true) == expected) << threads << " threads";
}

}  // namespace
}  // namespace slipnav::perception::internal
