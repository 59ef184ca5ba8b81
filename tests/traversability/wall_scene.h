#pragma once
// Level ground with a wall on it, for the body-collision tests of traversability and the planner.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "slipnav/maps/sim/scenes.h"

namespace slipnav::testing {

// A wall 0.5 m thick and 0.6 m high across y ∈ [−3, y_max] at x ∈ [0.75, 1.25] on level ground,
// cells every 5 cm: a gap for y > y_max.
inline std::vector<Eigen::Vector3d> Wall(double y_max = 0.5) {
  std::vector<Eigen::Vector3d> pts;
  for (double x = 0.775; x < 1.25; x += 0.05)
    for (double y = -2.975; y < y_max; y += 0.05)
      for (double z = 0.025; z < 0.6; z += 0.05) pts.emplace_back(x, y, z);
  return pts;
}

// The two-plane scene with both planes level: one flat floor in two halves (x < 0, x > 0).
inline std::shared_ptr<const maps::TerrainMap> LevelGround() {
  maps::TwoPlaneScene sc;
  sc.s2 = sc.s1;
  sc.s2.pitch_rad = 1e-9;
  return std::make_shared<const maps::TerrainMap>(maps::MakeTwoPlaneScene(sc));
}

}  // namespace slipnav::testing
