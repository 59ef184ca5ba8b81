#pragma once
// The command-line pose argument x,y,yaw_deg shared by `plan` and `benchmark`.

#include <cmath>
#include <sstream>
#include <string>

#include "slipnav/planner/planning.h"

namespace slipnav::app {

// Parses "a,b,c": three finite numbers.
inline bool ParseTriple(const std::string& text, double* a, double* b, double* c) {
  char c1, c2, extra;
  std::istringstream is(text);
  return (is >> *a >> c1 >> *b >> c2 >> *c) && c1 == ',' && c2 == ',' && !(is >> extra) && std::isfinite(*a) &&
         std::isfinite(*b) && std::isfinite(*c);
}

// Parses "a,b,...": exactly `n` finite numbers, comma-separated.
inline bool ParseNumbers(const std::string& text, std::size_t n, double* out) {
  std::istringstream is(text);
  for (std::size_t k = 0; k < n; ++k) {
    char comma = ',';
    if ((k > 0 && (!(is >> comma) || comma != ',')) || !(is >> out[k]) || !std::isfinite(out[k])) return false;
  }
  char extra;
  return !(is >> extra);
}

// Parses "x,y,yaw_deg" (metres, metres, degrees); on failure says why in *why.
inline bool ParsePose(const std::string& text, planner::Pose2* out, std::string* why) {
  double x, y, yaw_deg;
  if (!ParseTriple(text, &x, &y, &yaw_deg)) {
    *why = "'" + text + "': expected x,y,yaw_deg (metres, metres, degrees)";
    return false;
  }
  *out = {x, y, slip::DegToRad(yaw_deg)};
  return true;
}

}  // namespace slipnav::app
