#pragma once
// Between ROS messages and slipnav's plain data: clouds in, costmaps, terrain markers and plans out.
// The only place (with node.cc) where ROS types meet the library.

#include <string>

#include <Eigen/Geometry>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include "slipnav/maps/occupancy.h"
#include "slipnav/maps/terrain_map.h"
#include "slipnav/perception/cloud.h"
#include "slipnav/planner/planning.h"
#include "slipnav/traversability/costmap.h"

namespace slipnav::ros_node {

/// The message's points in the fixed frame (T_fixed_cloud applied). @throws perception::InputError
/// naming the problem (no x/y/z, steps that disagree with the data, big-endian, too many points, …).
perception::Cloud CloudFromMessage(const sensor_msgs::PointCloud2& msg, const Eigen::Isometry3d& T_fixed_cloud,
                                   const perception::ReadOptions& options);

/// An occupancy value (0 free … 100 lethal, −1 unknown) for an Isg, as map_server reads the
/// costmap files (mode scale, negate 0, occupied_thresh = 1 − threshold, free_thresh = 0.1): lethal
/// exactly where Isg < threshold. NaN (no ground seen) is −1, unknown.
std::int8_t OccupancyValue(float isg, double threshold);

/// Heading bin `heading` of the costmap (−1: the worst case over headings) as an OccupancyGrid.
nav_msgs::OccupancyGrid GridFromCostmap(const traversability::Costmap& costmap, int heading, double threshold,
                                        const std::string& frame, const ros::Time& stamp);

/// Surfaces as triangle lists coloured by slope (obstacles grey), edges as lines by kind.
visualization_msgs::MarkerArray TerrainMarkers(const maps::TerrainMap& map, const std::string& frame,
                                               const ros::Time& stamp);

/// The occupied cells (body collision's obstacles) as cubes of the occupancy's resolution.
visualization_msgs::Marker ObstacleMarker(const maps::OccupancyMap& occupancy, const std::string& frame,
                                          const ros::Time& stamp);

/// The plan's states as a Path, and its per-state Isg as spheres coloured red (0) … green (1), at the
/// height of the ground under them (5 cm above it, so that they are seen).
nav_msgs::Path PathFromPlan(const planner::PlanReport& plan, const maps::TerrainMap& map, const std::string& frame,
                            const ros::Time& stamp);
visualization_msgs::MarkerArray IsgMarkers(const planner::PlanReport& plan, const maps::TerrainMap& map,
                                           const std::string& frame, const ros::Time& stamp);

}  // namespace slipnav::ros_node
