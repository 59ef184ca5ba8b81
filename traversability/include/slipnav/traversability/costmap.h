#pragma once
/// @file
/// Slip costmaps for navigation stacks: Isg over a grid of the terrain map, per heading bin and the
/// worst case over headings. Plain data out; `slipnav costmap` writes them as map_server maps.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::traversability {

struct CostmapOptions {
  double resolution_m{0.05};
  int headings{16};  ///< bins of 360°/headings, bin k at yaw = k·360°/headings
  /// Threads evaluating the cells, 0: one per core. Every count gives the same costmap, bit for bit
  /// (each cell is computed by one thread, whole; the verdict counts are sums of integers).
  int threads{0};
};

/// Isg per cell: row 0 is the lowest y (cell (r, c) centred at origin + ((c + ½)·res, (r + ½)·res)).
/// Unknown (no ground under the cell's centre): NaN. Any state the evaluator rejects for another
/// reason than Isg (off the map, a gap, a lifted wheel, a collision…) counts 0: never safe.
struct Costmap {
  Eigen::Vector2d origin_xy{Eigen::Vector2d::Zero()};
  double resolution_m{0.05};
  int width{0}, height{0}, headings{0};
  /// The terrain map's frame_origin_m: the map frame's origin in the recording's frame [m].
  Eigen::Vector3d frame_origin_m{Eigen::Vector3d::Zero()};
  std::vector<float> isg;    ///< [heading][row][column]
  std::vector<float> worst;  ///< [row][column]: the minimum over the headings
  /// [heading][row][column]: each state's Rejection (kNone: accepted), kNoGround for a cell without
  /// ground. What UpdateCostmapWindow() keeps the verdict counts by.
  std::vector<std::uint8_t> rejection;
  static constexpr std::uint8_t kNoGround = 255;
  /// States (cell × heading, cells with ground) by verdict: [kNone] accepted, the rest by reason.
  std::array<std::int64_t, static_cast<size_t>(Rejection::kCount)> verdicts{};
  double YawRad(int k) const;
  float At(int heading, int row, int col) const { return isg[(static_cast<size_t>(heading) * height + row) * width + col]; }
  float WorstAt(int row, int col) const { return worst[static_cast<size_t>(row) * width + col]; }
};

/// The grid of a costmap: cell (r, c) centred at origin + ((c + ½)·res, (r + ½)·res).
struct CostmapGrid {
  Eigen::Vector2d origin_xy{Eigen::Vector2d::Zero()};
  double resolution_m{0.05};
  int width{0}, height{0};
};
/// Cells [row0, row0 + rows) × [col0, col0 + cols) of a grid.
struct CellWindow {
  int row0{0}, col0{0}, rows{0}, cols{0};
};

/// The grid ComputeCostmap() covers a map with: from the map's lower corner, enough cells of the
/// resolution to cover its extent. @throws std::invalid_argument for resolution ≤ 0 or not finite.
CostmapGrid CostmapGridFor(const maps::TerrainMap& map, double resolution_m);

/// The costmap of the whole map on CostmapGridFor()'s grid.
/// @throws std::invalid_argument for resolution ≤ 0, headings outside [1, 360], or more than 50 M
/// cells × headings.
Costmap ComputeCostmap(const PoseEvaluator& evaluator, const CostmapOptions& options);

/// The costmap of a window of `grid` (options.resolution_m is the grid's): its origin is the
/// window's lower corner and every cell's value is the one ComputeCostmap() gives it on the whole
/// grid, bit for bit — also when the evaluator's map is a tile of the whole map holding every
/// surface within PoseEvaluator::reach_xy_m() of the window, with the whole map's bounds
/// (PoseEvaluatorOptions::map_bounds_xy). What tiled and distributed runs are made of.
/// `threads` as CostmapOptions::threads (one, by default: a tile of a distributed run is one task).
/// @throws std::invalid_argument for a window outside the grid, or the cases of ComputeCostmap().
Costmap ComputeCostmapWindow(const PoseEvaluator& evaluator, int headings, const CostmapGrid& grid,
                             const CellWindow& window, int threads = 1);

/// The cells of `grid` whose states can see the terrain (or the occupied space) inside `changed_xy`:
/// those whose centres lie within `reach_m` of it (PoseEvaluator::reach_xy_m()), clipped to the
/// grid; empty (rows = cols = 0) when none does.
CellWindow WindowAround(const CostmapGrid& grid, const Eigen::AlignedBox2d& changed_xy, double reach_m);

/// An incremental update: recomputes the cells of `window` of `costmap` (ComputeCostmap()'s on
/// `grid`, or one updated before) with `evaluator`, whose map differs from the one `costmap` was
/// computed on only inside a box that `window` is WindowAround() of, with the same bounds. The
/// result — Isg, worst case, rejections and verdict counts — is the full recomputation's, bit for
/// bit. `threads` as CostmapOptions::threads.
/// @throws std::invalid_argument for a costmap of another grid or without its rejections, or a
/// window outside the grid.
void UpdateCostmapWindow(const PoseEvaluator& evaluator, const CostmapGrid& grid, const CellWindow& window,
                         int threads, Costmap* costmap);

}  // namespace slipnav::traversability
