#pragma once
/// @file
/// The occupancy map's file: an OctoMap `.bt` (OctoMap's compact binary format) of the occupied
/// space above the ground surfaces. OctoMap stays private. Every reader of a `.bt` in slipnav —
/// body collision included — goes through ReadOccupancyBt().

#include <string>

#include "slipnav/maps/occupancy.h"

namespace slipnav::maps::io {

/// The bytes of the `.bt` OctoMap writes for an OcTree at the occupancy's resolution in which the
/// cell of every point is marked occupied (endpoint updates, no ray casting: the free space of a
/// terrain cloud is not needed for body collision), then made maximum-likelihood and pruned (what
/// `octomap::OcTree::writeBinary()` does), encoded from the cells directly. Points outside the
/// tree's extent (2^15 cells from the origin along an axis) are skipped, as OctoMap skips them.
/// @throws std::runtime_error for a resolution that is not positive.
std::string EncodeOccupancyBt(const OccupancyMap& occupancy);

/// Writes EncodeOccupancyBt(occupancy). A nonzero frame_origin_m is written as a comment line of
/// the header, which OctoMap's readers skip:
///   # slipnav frame_origin_m X Y Z
/// @throws std::runtime_error
void WriteOccupancyBt(const std::string& path, const OccupancyMap& occupancy);

/// Checks that a file is a well-formed OctoMap binary tree before OctoMap reads it: OctoMap's own
/// reader recurses as deep as corrupt data says (a stack overflow) and trusts the header. Walks the
/// header and every node (at most 16 levels, within the file, as many nodes as the header's size).
/// @throws std::runtime_error naming the file and what is wrong.
void CheckOccupancyBt(const std::string& path);

/// Reads a `.bt` (checked first): its resolution, the centre of every occupied cell at that
/// resolution (a pruned leaf is listed cell by cell) and the frame_origin_m comment where the header
/// has one. @throws std::runtime_error naming the file.
OccupancyMap ReadOccupancyBt(const std::string& path);

}  // namespace slipnav::maps::io
