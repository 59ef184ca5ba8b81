#pragma once
/// @file
/// Body collision: the robot's chassis as a box against the occupied space of the terrain
/// (maps::OccupancyMap: what perception finds, or a `.bt` read by maps::io::ReadOccupancyBt),
/// through FCL's box-vs-fcl::OcTree query. FCL and OctoMap stay in the .cc: this header is Eigen
/// and std only. Immutable after construction, so thread safe.

#include <cstddef>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slipnav/maps/occupancy.h"
#include "slipnav/slip/robot_model.h"

namespace slipnav::traversability {

/// The chassis as a box in the robot frame C (Xc forward, Zc along the support plane's normal).
struct BodyBox {
  double length_m{0.6}, width_m{0.398}, height_m{0.25};
  double clearance_m{0.06};  ///< from the support plane to the box's bottom [m]
  double x_offset_m{0.009};  ///< box centre ahead of Oc along Xc [m]
};

/// A box around the robot's wheels: wheelbase + one wheel diameter long, the track wide, 0.25 m
/// high, 6 cm above the ground, centred between the front and rear contact lines.
BodyBox BodyBoxFor(const slip::RobotModel& robot);

class BodyCollision {
 public:
  /// An occupancy tree of the map's resolution with every cell holding one of its points occupied.
  /// @throws std::invalid_argument for a resolution that is not > 0.
  BodyCollision(const maps::OccupancyMap& occupancy, BodyBox box);

  /// The pose of the box's centre for a robot whose support plane has unit normal `n_W` through
  /// `on_plane_W` (a point under Oc), heading `yaw_rad`.
  Eigen::Isometry3d BoxPose(const Eigen::Vector3d& on_plane_W, const Eigen::Vector3d& n_W, double yaw_rad) const;
  /// True when the box at `T_W_box` overlaps an occupied cell.
  bool InCollision(const Eigen::Isometry3d& T_W_box) const;

  const BodyBox& box() const { return box_; }
  std::size_t occupied_cells() const { return cells_; }  ///< distinct occupied cells

  struct Impl;  ///< opaque: the FCL objects

 private:
  std::shared_ptr<const Impl> impl_;
  BodyBox box_;
  std::size_t cells_{0};
};

}  // namespace slipnav::traversability
