#pragma once
/// @file
/// Frames, angles and units of slipnav, written down once. Every doc comment of slip/ points here.
///
/// Units: SI inside (metres, newtons, radians). Degrees appear only at file and command-line
/// edges, in names ending in `_deg`. The paper (Garcia & Duarte 2025) and the JSON exchange format
/// (docs/slip-model.md §13) use millimetres; the model is homogeneous in length (slip-model.md §11,
/// I10), so μ and Is do not depend on the unit.
///
/// Frames (slip-model.md §2.1):
///  - W  (`Xw Yw Zw`): global frame, `Zw` vertical and up; `Xw` is the horizontal projection of the
///       robot's forward direction. Yaw is not modelled: every attitude has zero yaw in W.
///  - C  (`Xc Yc Zc`): robot frame. `Xc` forward, `Yc` left, `Zc` normal to the plane of the four
///       wheel contact points, away from the ground. Origin `Oc`: where the arm's revolute axis meets
///       that plane.
///  - Si (`Xs Ys Zs`, i = 1, 2): frame of inclined surface i. `Zs` is its upward normal and `Xs` the
///       in-plane direction that lies in the vertical plane `Xw Zw`.
///
/// Attitude of a frame (robot or surface) by roll α and pitch φ (slip-model.md §2.2, paper eq 6):
///
///     R(α, φ) = Ry(φ)·Rx(α) = [  cφ   sφ·sα   sφ·cα ]
///                             [  0    cα      −sα   ]
///                             [ −sφ   cφ·sα   cφ·cα ]
///
/// maps frame coordinates to W (the Z-Y-X Euler sequence with yaw 0). Consequences:
///  - φ > 0 is nose down (the frame's X axis points below the horizon);
///  - α > 0 is left side up;
///  - the frame's normal in W is n = R·e_z = (sφ·cα, −sα, cφ·cα).
/// Both angles must lie in (−π/2, π/2).
///
/// Friction-force directions δ are measured in the plane of their surface, from `Xs` towards `Ys`.
/// Reported angles are wrapped to (−π, π] by Wrap().

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "slipnav/common/angles.h"

namespace slipnav::slip {

/// Roll and pitch of a frame relative to W, with the convention above. [rad]
struct Attitude {
  double roll_rad{0.0};   ///< α, positive = left side up.
  double pitch_rad{0.0};  ///< φ, positive = nose down.
};

using slipnav::DegToRad;  // slipnav/common/angles.h
using slipnav::kPi;
using slipnav::RadToDeg;

/// Wraps an angle to (−π, π] exactly as slip-model.md §1 defines it: y = fmod(x + π, 2π); y += 2π if y ≤ 0;
/// result y − π. Both π and −π give π.
/// Values already in (−π, π] are returned unchanged, and values within one turn of that range are
/// shifted by 2π (the fmod form would only add rounding, and costs more than the rest of a wrap).
inline double Wrap(double x_rad) {
  if (x_rad > -kPi && x_rad <= kPi) return x_rad;
  if (x_rad > kPi && x_rad <= 3.0 * kPi) {
    const double y = x_rad - 2.0 * kPi;
    return y > -kPi ? y : kPi;
  }
  if (x_rad <= -kPi && x_rad > -3.0 * kPi) {
    const double y = x_rad + 2.0 * kPi;
    return y <= kPi ? y : kPi;
  }
  double y = std::fmod(x_rad + kPi, 2.0 * kPi);
  if (y <= 0.0) y += 2.0 * kPi;
  return y - kPi;
}

/// R(α, φ) = Ry(φ)·Rx(α): frame → W (slip-model.md §2.2, paper eqs 6 and 42).
inline Eigen::Matrix3d AttitudeMatrix(const Attitude& att) {
  const double sa = std::sin(att.roll_rad), ca = std::cos(att.roll_rad);
  const double sp = std::sin(att.pitch_rad), cp = std::cos(att.pitch_rad);
  Eigen::Matrix3d R;
  // clang-format off
  R <<  cp,  sp * sa,  sp * ca,
       0.0,       ca,      -sa,
       -sp,  cp * sa,  cp * ca;
  // clang-format on
  return R;
}

/// Unit normal of a frame's XY plane in W: n = R(α, φ)·e_z = (sφ·cα, −sα, cφ·cα) (slip-model.md §2.2).
inline Eigen::Vector3d NormalInWorld(const Attitude& att) {
  const double ca = std::cos(att.roll_rad);
  return {std::sin(att.pitch_rad) * ca, -std::sin(att.roll_rad), std::cos(att.pitch_rad) * ca};
}

/// Inverse of NormalInWorld for an upward normal (n_z > 0): α = −asin(n_y), φ = atan2(n_x, n_z)
/// (slip-model.md §2.3). The normal need not be unit length.
inline Attitude AttitudeFromNormal(const Eigen::Vector3d& n_W) {
  const Eigen::Vector3d n = n_W.normalized();
  return {-std::asin(std::clamp(n.y(), -1.0, 1.0)), std::atan2(n.x(), n.z())};
}

/// Inclination θ: angle between the frame's normal and the vertical, θ = arccos(cα·cφ), with the
/// argument clamped to [−1, 1] (slip-model.md §2.3).
inline double Inclination(const Attitude& att) {
  return std::acos(std::clamp(std::cos(att.roll_rad) * std::cos(att.pitch_rad), -1.0, 1.0));
}

}  // namespace slipnav::slip
