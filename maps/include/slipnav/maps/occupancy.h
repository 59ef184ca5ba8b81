#pragma once
/// @file
/// The occupied space above the ground: what body collision tests the chassis against. Plain data;
/// its file format is OctoMap's `.bt` (slipnav/maps/io/occupancy.h).

#include <vector>

#include <Eigen/Core>

namespace slipnav::maps {

/// Occupied cells of a regular grid of `resolution_m`, each given by a point inside it (perception
/// gives the centroid of the voxel's points, a `.bt` file the cell's centre). World frame W [m].
struct OccupancyMap {
  double resolution_m{0.05};
  std::vector<Eigen::Vector3d> occupied_W;
  /// Where W's origin lies in the recorded cloud's own frame (the shift a georeferenced cloud was
  /// read with; the terrain map's frame_origin_m) [m]. Zero when the cloud was not shifted.
  Eigen::Vector3d frame_origin_m{Eigen::Vector3d::Zero()};
};

}  // namespace slipnav::maps
