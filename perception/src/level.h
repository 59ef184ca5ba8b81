#pragma once
// Automatic levelling.

#include <vector>

#include <Eigen/Core>

namespace slipnav::perception::internal {

/// The normal of the dominant plane within `max_tilt_rad` of `guess` (RANSAC on a subsample,
/// through PCL), oriented along `guess`. @throws InputError when no such plane is found.
Eigen::Vector3d EstimateUp(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& guess,
                           double max_tilt_rad);

}  // namespace slipnav::perception::internal
