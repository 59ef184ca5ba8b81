// The `.bt` encoder against OctoMap itself: for every set of occupied points, the bytes are those
// OctoMap writes after marking the same points occupied in an OcTree, making it maximum-likelihood
// and pruning it (the sequence of octomap::OcTree::writeBinary()).

#include <gtest/gtest.h>

#include <iostream>
#include <random>
#include <sstream>

#include <octomap/OcTree.h>

#include "slipnav/maps/io/occupancy.h"

namespace slipnav::maps::io {
namespace {

std::string OctoMapsBytes(double resolution_m, const std::vector<Eigen::Vector3d>& points) {
  std::streambuf* quiet = std::cerr.rdbuf(nullptr);  // OctoMap reports points outside its extent
  octomap::OcTree tree(resolution_m);
  for (const auto& p : points)
    tree.updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                    true, true);
  tree.updateInnerOccupancy();
  std::ostringstream bt;
  tree.writeBinary(bt);
  std::cerr.rdbuf(quiet);
  return bt.str();
}

void ExpectOctoMapsBytes(double resolution_m, const std::vector<Eigen::Vector3d>& points) {
  const std::string ours = EncodeOccupancyBt({resolution_m, points});
  const std::string theirs = OctoMapsBytes(resolution_m, points);
  ASSERT_EQ(ours.size(), theirs.size()) << points.size() << " points at " << resolution_m << " m";
  EXPECT_TRUE(ours == theirs) << points.size() << " points at " << resolution_m << " m";
}

TEST(OccupancyBt, TheBytesAreOctoMapsForScatteredCellsAndRepeats) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (const double res : {0.05, 0.1, 0.037}) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng), u(rng), 0.3 * u(rng));
    for (int i = 0; i < 300; ++i) pts.push_back(pts[static_cast<std::size_t>(i) * 7]);  // cells hit again
    ExpectOctoMapsBytes(res, pts);
  }
}

// Full blocks of cells, aligned and not, prune into leaves of one, two and three levels up; points
// on cell borders and on both sides of the origin.
TEST(OccupancyBt, TheBytesAreOctoMapsWhereWholeBlocksPrune) {
  const double res = 0.125;  // a binary fraction: every corner below is exact
  std::vector<Eigen::Vector3d> pts;
  auto block = [&](int x0, int y0, int z0, int n) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) pts.emplace_back((x0 + i + 0.5) * res, (y0 + j + 0.5) * res, (z0 + k + 0.5) * res);
  };
  block(0, 0, 0, 8);     // prunes to one leaf three levels up
  block(-16, 8, -8, 4);  // two levels
  block(3, -5, 9, 6);    // not aligned: only its aligned 2 × 2 × 2 and 4 × 4 × 4 parts prune
  for (int i = -20; i <= 20; ++i) pts.emplace_back(i * res, -i * res, 0.0);  // on cell borders
  ExpectOctoMapsBytes(res, pts);
}

// Points beyond the tree's extent are skipped as OctoMap skips them; no points, no tree.
TEST(OccupancyBt, TheBytesAreOctoMapsAtTheTreesEdgeAndForNoCells) {
  const double res = 0.05;
  const double edge = 32768 * res;
  ExpectOctoMapsBytes(res, {{edge - 0.001, 0.0, 0.0}, {-edge, 1.0, 1.0}, {edge + 0.01, 0.0, 0.0}, {1e7, 2.0, 0.0},
                            {0.0, -edge - 0.01, 0.0}, {0.3, 0.2, 0.1}});
  ExpectOctoMapsBytes(res, {{1e7, 0.0, 0.0}});
  ExpectOctoMapsBytes(res, {});
  EXPECT_THROW(EncodeOccupancyBt({0.0, {}}), std::runtime_error);
}

}  // namespace
}  // namespace slipnav::maps::io
