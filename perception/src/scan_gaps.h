#pragma once
// Ground seen from one place by a spinning LiDAR: the gaps between its rings bridged.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "regions.h"

namespace slipnav::perception::internal {

/// A voxel along its ray from the sensor: the azimuth bin it falls in, its range in XY.
struct RayHit {
  std::int64_t azimuth_bin;
  double range_m;
  std::int32_t voxel;
};

/// The raster cells (the voxel grid's (i, j) columns) that bridge ring gaps, per region.
struct GapFill {
  std::vector<std::vector<Eigen::Vector2i>> cells;  ///< per region
};

/// The range-adaptive neighbourhood of a single scan: a voxel whose neighbourhood is a line (a ring
/// arc, its spread across under a quarter voxel) also has the voxels consecutive to it along its ray
/// from the sensor, across a ring gap of at most scan_gap_per_range × range (and scan_gap_max_m)
/// and at most half as high as it is long, as neighbours: the two rings then give it a plane's
/// normal and let the growing cross the gap. Appends them to the grid's neighbour lists, and
/// returns every voxel along its ray, sorted by azimuth bin then range (BridgeScanGaps' input).
std::vector<RayHit> AddRingNeighbours(const PerceptionConfig& c, VoxelGrid* g);

/// A spinning LiDAR sees level ground as rings whose spacing grows with range (0.3–2 m and more
/// within 20 m), and the growing finds a thin region per ring. Seen from the sensor (the cloud
/// frame's origin, the world origin once levelled), two voxels that are consecutive along a ray —
/// nothing returned between them in that azimuth — with a gap of at most
/// scan_gap_per_range × range (and scan_gap_max_m) are neighbours across a ring gap: their
/// regions are merged where the union is one plane within assign_rms_m, and the cells between the
/// two voxels are ground of that region (unobserved, not a hole: a beam that had hit a hole would
/// have returned from below, between them). A merged set of regions keeps its lowest id; the
/// others are left empty.
/// `hits`: AddRingNeighbours()' for this grid.
GapFill BridgeScanGaps(const VoxelGrid& g, const PerceptionConfig& c, std::vector<RayHit> hits, Regions* r);

}  // namespace slipnav::perception::internal
