// The voxel grid every stage shares (perception/src/voxel_grid.h): its voxels and point moments
// against sums over the points themselves, and the same grid whether the sort runs over the whole
// cloud at once or slab by slab.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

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
  VoxelGrid whole, slabs;
  BuildVoxelGrid(pts, keep, mu, size, &whole);
  BuildVoxelGrid(pts, keep, mu, size, &slabs, 1000);  // about 60 slabs of a few x rows each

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
    EXPECT_EQ(whole.moments[v].n, t.n);
    EXPECT_LT((whole.moments[v].s - t.s).norm(), 1e-9);
    EXPECT_LT((whole.moments[v].SecondMoment() - t.ss).norm(), 1e-9);
    EXPECT_NEAR(whole.moments[v].mu_sum, t.mu, 1e-9);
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

  // Slab by slab: the same grid, bit for bit.
  ASSERT_EQ(slabs.Size(), whole.Size());
  EXPECT_TRUE(slabs.origin == whole.origin);
  for (std::size_t u = 0; u < whole.Size(); ++u) {
    ASSERT_EQ(slabs.ijk[u], whole.ijk[u]);
    ASSERT_EQ(slabs.moments[u].n, whole.moments[u].n);
    ASSERT_TRUE(slabs.moments[u].s == whole.moments[u].s);
    ASSERT_TRUE(slabs.moments[u].ss == whole.moments[u].ss);
    ASSERT_EQ(slabs.moments[u].mu_sum, whole.moments[u].mu_sum);
  }
  EXPECT_TRUE(slabs.point_voxel == whole.point_voxel);
  EXPECT_TRUE(slabs.column_first == whole.column_first);
}

}  // namespace
}  // namespace slipnav::perception::internal
