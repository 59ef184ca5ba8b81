#pragma once
// The command-line pose argument x,y,yaw_deg shared by `plan` and `benchmark`.

#include <cmath>
#include <sstream>
#include <string>

#include "slipnav/planner/planning.h"

namespace slipnav::app {

// Parses "x,y,yaw_deg" (metres, metres, degrees); on failure says why in *why.
inline bool ParsePose(const std::string& text, planner::Pose2* out, std::string* why) {
  double x, y, yaw_deg;
  char c1, c2, extra;
  std::istringstream is(text);
  if (!(is >> x >> c1 >> y >> c2 >> yaw_deg) || c1 != ',' || c2 != ',' || (is >> extra) || !std::isfinite(x) ||
      !std::isfinite(y) || !std::isfinite(yaw_deg)) {
    *why = "'" + text + "': expected x,y,yaw_deg (metres, metres, degrees)";
    return false;
  }
  *out = {x, y, slip::DegToRad(yaw_deg)};
  return true;
}

}  // namespace slipnav::app
