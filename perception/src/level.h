#pragma once
// Automatic levelling.

#include <vector>

#include <Eigen/Core>

namespace slipnav::perception::internal {

/// The normal of the dominant plane within `max_tilt_rad` of `guess` (RANSAC on a subsample of at
/// most 50 000 points, refined by a least-squares fit to its inliers), oriented along `guess`.
/// Repeatable: the samples come from a fixed-seed generator, and the hypotheses are scored on
/// `threads` threads (0: one per core) with the same result for any count. @throws InputError
/// when no such plane is found.
Eigen::Vector3d EstimateUp(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& guess,
                           double max_tilt_rad, int threads = 1);

}  // namespace slipnav::perception::internal
