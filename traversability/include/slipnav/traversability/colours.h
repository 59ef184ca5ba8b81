#pragma once
/// @file
/// The colours slipnav draws terrain and slip with, the same in its pictures and its ROS markers:
/// surfaces by slope, states by Isg.

#include <algorithm>

#include "slipnav/slip/conventions.h"

namespace slipnav::traversability {

struct Rgb {
  double r{0}, g{0}, b{0};  ///< each in [0, 1]
};

/// Light green (level) to red (35° and steeper); obstacle faces grey.
inline Rgb SlopeColour(double slope_rad, bool traversable) {
  if (!traversable) return {0.45, 0.45, 0.48};
  const double t = std::clamp(slope_rad / slip::DegToRad(35.0), 0.0, 1.0);
  return {0.80 + 0.10 * t, 0.90 - 0.55 * t, 0.78 - 0.68 * t};
}

/// Red (0) through yellow (0.4) to green (1).
inline Rgb IsgColour(double isg) {
  const double v = std::clamp(isg, 0.0, 1.0);
  if (v < 0.4) return {0.85, 0.10 + 1.9 * v, 0.05};
  return {0.85 - 1.3 * (v - 0.4), 0.86, 0.05 + 0.2 * (v - 0.4)};
}

}  // namespace slipnav::traversability
