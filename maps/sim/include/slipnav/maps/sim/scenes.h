#pragma once
/// @file
/// Analytic terrain scenes with exact ground truth: the paper's Tab. 4 obstacles (slip-model.md §12.3), ramps,
/// ridges, valleys and steps. Each is a TerrainMap whose surfaces, edges and pairs are exact, so tests
/// and the planner can run on them without a point cloud. Robot heading +Xw crosses the obstacle.

#include "slipnav/maps/terrain_map.h"
#include "slipnav/slip/conventions.h"

namespace slipnav::maps {

/// Two planes meeting (or stepping) along a line, on the rectangle [−half_length, half_length] ×
/// [−half_width, half_width]. S1 is the side the robot starts on.
struct TwoPlaneScene {
  slip::Attitude s1{}, s2{};          ///< surface attitudes for a robot heading +Xw (conventions.h)
  double mu_s1{0.6}, mu_s2{0.6};
  bool lateral{false};                ///< false: the edge runs across the heading (a front crossing, at x = 0);
                                      ///< true: along it (a lateral crossing, at y = 0, S2 on the right, y < 0)
  double step_m{0.0};                 ///< S2 lowered by this much at the edge (0: the planes meet)
  double half_length_m{3.0}, half_width_m{2.0};
  IndexOptions index{};
};

/// Builds the scene: the exact intersection line of the two planes (or the step line), the two
/// clipped boundary polygons, one edge and one pair. @throws std::invalid_argument for planes
/// that do not cross inside the rectangle.
TerrainMap MakeTwoPlaneScene(const TwoPlaneScene& scene);

/// The paper's Tab. 4 obstacles (slip-model.md §12.3): 'A' frontal ascent, 'B' lateral descent, 'C' lateral
/// trench (parallel planes, with a 0.1 m step). @throws std::invalid_argument for another letter.
TwoPlaneScene Tab4Scene(char which);

/// A ramp: level ground, a slope of `slope_rad` rising along +Xw from x = 0 to x = length, and a
/// level plateau after it (two edges: concave at the foot, convex at the top; two pairs).
TerrainMap MakeRampScene(double slope_rad, double length_m, double mu_s = 0.6, IndexOptions index = {});

/// The planner's default scene: level ground, a plateau `height_m` up, and two ramps leading to it
/// side by side — a gentle one (y > 0) and a steep one (y < 0) straight ahead of the start. With
/// μs = `mu_s` the steep ramp is below Isg 0.2 when tan(steep) > 0.8 μs (slip-model.md §12.2).
struct TwoRampScene {
  double gentle_rad{DegToRad(8.0)};
  double steep_rad{DegToRad(26.0)};
  double height_m{0.5};
  double mu_s{0.6};
  double half_width_m{3.0};
  IndexOptions index{};
};
TerrainMap MakeTwoRampScene(const TwoRampScene& scene = {});

}  // namespace slipnav::maps
