#pragma once
/// @file
/// Degrees and radians. Inside slipnav every angle is in radians; degrees appear only at file and
/// command-line edges, in names ending in `_deg`, and in defaults written as DegToRad(…).

namespace slipnav {

/// π, the double nearest to it (std::numbers::pi; spelt out so that C++17 users can include this).
inline constexpr double kPi = 3.141592653589793238462643383279502884;

/// Degrees → radians (file and command-line edges, and readable defaults).
constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
/// Radians → degrees (file and command-line edges only).
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }

}  // namespace slipnav
