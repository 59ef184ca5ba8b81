#pragma once
// Ground seen from one place by a spinning LiDAR: the gaps between its rings bridged.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "regions.h"

namespace slipnav::perception::internal {

/// The raster cells (the voxel grid's (i, j) columns) that bridge ring gaps, per region.
struct GapFill {
  std::vector<std::vector<Eigen::Vector2i>> cells;  ///< per region
  /// Where two planes meet inside a ring gap (grid XY), between voxels a and b: a point of the
  /// edge between their surfaces, which no voxel columns touch.
  struct Crease {
    std::int32_t a, b;
    Eigen::Vector2d at;
  };
  std::vector<Crease> creases;
  /// Unobserved ground between the facing ends of two rings on different planes that meet nowhere
  /// inside the gap: the plane through both ends (a ramp between them), its cells. It holds no
  /// return of its own.
  struct Ramp {
    std::int32_t inner, outer;  ///< the regions on its near and far side, seen from the sensor
    PlaneFit plane;             ///< grid coordinates
    Moments ends;               ///< the rings' end voxels (their centroids, one point each)
    std::vector<Eigen::Vector2i> cells;
  };
  std::vector<Ramp> ramps;
};

/// What BridgeScanGaps() keeps of AddRingNeighbours()' march along each voxel's ray on the same
/// grid: per voxel, where the march found no voxel, 1 + the index of the last half-voxel sample it
/// took (its reach along the ray; 0: it found one, or reached past 254 samples). Where no column
/// within that reach holds an outlier, the march that passes over the outliers finds none either.
/// One byte a voxel: it lives beside the neighbour lists, through the growing.
struct RingMarch {
  Eigen::Vector2d sensor_xy{Eigen::Vector2d::Zero()};
  BigVector<std::uint8_t> none_within;
};

/// The range-adaptive neighbourhood of a single scan: each voxel also has, as a neighbour, the
/// next voxel along its ray from the sensor across a ring gap — the first occupied column beyond
/// 1.5 voxels on that ray, within scan_gap_per_range × range (and scan_gap_max_m), when the gap
/// rises at most half as much as it runs — and that voxel has it. A ring arc's neighbourhood alone
/// is a line; with the next ring it is a plane's, and growing crosses the gap. Appends them to the
/// grid's neighbour lists.
/// `sensor_xy`: where the sensor stood, in the levelled (world) frame. Only the voxels at either
/// end of a step along a ray whose neighbourhood is line-like take the new neighbours (LineLike);
/// `line_like` (optional): per voxel, 2 line-like, 1 not, 0 not known (then tested here), from
/// the fits of the lists as they are. `gained` (optional): per voxel, 1 where its list grew.
/// `march` (optional): the march, for BridgeScanGaps().
void AddRingNeighbours(const PerceptionConfig& c, const Eigen::Vector2d& sensor_xy, VoxelGrid* g,
                       const std::vector<char>* line_like = nullptr, std::vector<char>* gained = nullptr,
                       RingMarch* march = nullptr);
/// Whether a voxel's neighbourhood, of moments m and plane fit f, is line-like: its points spread
/// along one direction only (a ring's arc seen alone), less than half a voxel across it.
bool LineLike(const VoxelGrid& g, const Moments& m, const PlaneFit& f);

/// A spinning LiDAR sees level ground as rings whose spacing grows with range (0.3–2 m and more
/// within 20 m), and the growing finds a thin region per ring. Seen from the sensor
/// (Cloud::sensor_m, levelled), two voxels that are consecutive along a ray —
/// nothing returned between them in that azimuth — with a gap of at most
/// scan_gap_per_range × range (and scan_gap_max_m) are neighbours across a ring gap, where each
/// lies on the other's region plane (behind a drop the next return lies below it): their
/// regions are merged where the union is one plane within assign_rms_m, and the cells between the
/// two voxels are ground of that region (unobserved, not a hole: a beam that had hit a hole would
/// have returned from below, between them). Between two regions on different ground planes within
/// scan_gap_crease_max of each other that meet inside the gap (on two rays or more), the cells up
/// to the line where they meet are each plane's; next to a ring arc alone on a wide region's plane
/// they are that region's. Between two regions on different planes that meet nowhere inside the
/// gap, along scan_gap_ramp_min_rays rays or more, the cells are a ramp's (GapFill::Ramp) where
/// the ends of both rings lie on one plane within assign_rms_m (each within step_min_height_m)
/// that tilts at most scan_gap_ramp_max from each of them. A merged set of regions keeps its lowest id; the
/// others are left empty. Outliers are no returns: the ray goes on past them. `march` (optional):
/// AddRingNeighbours()' march on the same grid, which saves marching again where it is the same.
GapFill BridgeScanGaps(const VoxelGrid& g, const PerceptionConfig& c, const Eigen::Vector2d& sensor_xy, Regions* r,
                       const RingMarch* march = nullptr);

}  // namespace slipnav::perception::internal
