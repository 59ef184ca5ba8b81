// A surface's attitude in a robot's heading frame.

#include "slipnav/traversability/surface_attitude.h"

#include <cmath>

namespace slipnav::traversability {

slip::Attitude SurfaceAttitudeForHeading(const Eigen::Vector3d& n_W, double yaw_rad) {
  return SurfaceAttitudeForHeading(n_W, std::cos(yaw_rad), std::sin(yaw_rad));
}

slip::Attitude SurfaceAttitudeForHeading(const Eigen::Vector3d& n_W, double c, double s) {
  // The normal in the heading frame H: X_H = (c, s, 0), Y_H = (−s, c, 0), Z_H = Z_W.
  const Eigen::Vector3d n_H(c * n_W.x() + s * n_W.y(), -s * n_W.x() + c * n_W.y(), n_W.z());
  return slip::AttitudeFromNormal(n_H);
}

}  // namespace slipnav::traversability
