#pragma once
/// @file
/// The occupancy map for body collision: an OctoMap (`.bt`, OctoMap's compact binary format) of the
/// occupied space above the ground surfaces. OctoMap stays private; the planner reads the same file
/// into an fcl::OcTree.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace slipnav::maps::io {

/// Marks the cell of every point occupied (endpoint updates, no ray casting: the free space of a
/// terrain cloud is not needed for body collision) and writes the tree. @throws std::runtime_error
void WriteOccupancyBt(const std::string& path, const std::vector<Eigen::Vector3d>& occupied_W, double resolution_m);

/// Checks that a file is a well-formed OctoMap binary tree before OctoMap reads it: OctoMap's own
/// reader recurses as deep as corrupt data says (a stack overflow) and trusts the header. Walks the
/// header and every node (at most 16 levels, within the file, as many nodes as the header's size).
/// @throws std::runtime_error naming the file and what is wrong.
void CheckOccupancyBt(const std::string& path);

/// Reads a `.bt` (checked first) and returns the centres of its occupied leaves (at the finest level) and its
/// resolution. @throws std::runtime_error naming the file.
std::vector<Eigen::Vector3d> ReadOccupancyBt(const std::string& path, double* resolution_m = nullptr);

}  // namespace slipnav::maps::io
