#pragma once
// The validation protocols: the paper's four-wheel tests a–f with F5 = 0, 15, 30, 45 N, the
// two-wheel-plus-end-effector runs of its Fig. 13, and the real-robot platform of its Fig. 18.

#include <vector>

#include "compare.h"

namespace slipnav::validation {

inline constexpr double kRateDegPerS = 0.25;  // surface rotation: slow enough for quasi-statics

std::vector<Protocol> FourWheelProtocols();
std::vector<Protocol> TwoWheelProtocols();
std::vector<Protocol> PlatformProtocols();  // Fig. 18
// Compound slopes: a front crossing on a cross-slope (g), a lateral crossing on a longitudinal
// slope (h); and two-direction rotations about a hinge 45° off the axes (k, l).
std::vector<Protocol> CompoundProtocols();
// Tip-over before slip: a tall robot (CoG 0.30 m up instead of 0.18 m) on one plane of μs = 1.0
// rolling about Xw at 0.5°/s, the arm ahead, swung downhill or uphill (the CoG moves 35 mm), or
// raised (d2 = 0). Each starts 4° before the closed-form onset atan((y_t/2 ± y_g)/z_g); the robot
// tips 5–14° before it would slide (atan 1.0 = 45°).
std::vector<Protocol> TipOverProtocols();
// One plane of roll α with μs = 0.522, turning about Xw from `start_roll_deg` (slip-model.md §12.1 oracle).
Protocol SingleSurfaceOracle(double start_roll_deg = 20.0, double rate_deg_s = kRateDegPerS);

}  // namespace slipnav::validation
