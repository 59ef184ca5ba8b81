#pragma once
// Pictures of what the planner saw (Cairo): a top view of the terrain coloured by slope, its edges,
// the path coloured by Isg with start and goal, and a plot of Isg against distance.

#include <string>
#include <vector>

#include "slipnav/maps/terrain_map.h"
#include "slipnav/planner/planning.h"
#include "slipnav/traversability/colours.h"

namespace slipnav::app {

struct PictureOptions {
  int width_px{1000};
  std::string title;
  const std::vector<planner::PathState>* path{nullptr};  ///< null: the terrain only
  const planner::Pose2* start{nullptr};
  const planner::Pose2* goal{nullptr};
  double threshold{0.2};
};

// The colours of surfaces by slope and of path states by Isg (shared with the ROS markers).
using traversability::IsgColour;
using traversability::Rgb;
using traversability::SlopeColour;

/// The colour of the top view's metric grid lines (drawn over the surfaces, one pixel wide).
inline constexpr Rgb kGridColour{0.45, 0.45, 0.45};
/// The metric grid's spacing for a map `extent_m` across: 1, 2 or 5 × 10^k m, eight lines or so.
double MetricGridStep(double extent_m);

/// Writes the PNG: the top view with a metric grid and its coordinates [m]. @throws std::runtime_error naming the file when it cannot be written.
void WriteTerrainPng(const std::string& png_path, const maps::TerrainMap& map, const PictureOptions& options);

/// Where the top view puts a world point (x, y) in pixels, for the same map and options.
void WorldToPixel(const maps::TerrainMap& map, const PictureOptions& options, double x, double y, double* px,
                  double* py);

}  // namespace slipnav::app
