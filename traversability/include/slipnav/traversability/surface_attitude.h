#pragma once
/// @file
/// A terrain surface as the slip core sees it from a robot with a given heading.

#include <Eigen/Core>

#include "slipnav/slip/conventions.h"

namespace slipnav::traversability {

/// Roll and pitch (slip/conventions.h) of a plane with unit normal n_W as seen by a robot heading
/// `yaw_rad` (about Zw, 0 = along Xw): the normal expressed in the heading frame H, then
/// α = −asin(n_y), φ = atan2(n_x, n_z) (docs/slip-model.md §2.3). This is what the slip core takes
/// as a surface's attitude.
slip::Attitude SurfaceAttitudeForHeading(const Eigen::Vector3d& n_W, double yaw_rad);
/// The same with cos and sin of the heading given (a caller with several planes at one heading).
slip::Attitude SurfaceAttitudeForHeading(const Eigen::Vector3d& n_W, double cos_yaw, double sin_yaw);

}  // namespace slipnav::traversability
