#pragma once
/// @file
/// Slip costmaps for navigation stacks: Isg over a grid of the terrain map, per heading bin and the
/// worst case over headings. Plain data out; `slipnav costmap` writes them as map_server maps.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::traversability {

struct CostmapOptions {
  double resolution_m{0.05};
  int headings{16};  ///< bins of 360°/headings, bin k at yaw = k·360°/headings
};

/// Isg per cell: row 0 is the lowest y (cell (r, c) centred at origin + ((c + ½)·res, (r + ½)·res)).
/// Unknown (no ground under the cell's centre): NaN. Any state the evaluator rejects for another
/// reason than Isg (off the map, a gap, a lifted wheel, a collision…) counts 0: never safe.
struct Costmap {
  Eigen::Vector2d origin_xy{Eigen::Vector2d::Zero()};
  double resolution_m{0.05};
  int width{0}, height{0}, headings{0};
  std::vector<float> isg;    ///< [heading][row][column]
  std::vector<float> worst;  ///< [row][column]: the minimum over the headings
  /// States (cell × heading, cells with ground) by verdict: [kNone] accepted, the rest by reason.
  std::array<std::int64_t, static_cast<size_t>(Rejection::kCount)> verdicts{};
  double YawRad(int k) const;
  float At(int heading, int row, int col) const { return isg[(static_cast<size_t>(heading) * height + row) * width + col]; }
  float WorstAt(int row, int col) const { return worst[static_cast<size_t>(row) * width + col]; }
};

/// @throws std::invalid_argument for resolution ≤ 0, headings < 1, or more than 50 M cells.
Costmap ComputeCostmap(const PoseEvaluator& evaluator, const CostmapOptions& options);

}  // namespace slipnav::traversability
