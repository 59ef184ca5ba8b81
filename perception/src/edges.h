#pragma once
// Adjacency, edges and surface pairs between the traversable surfaces.

#include <map>
#include <utility>
#include <vector>

#include "slipnav/maps/terrain_map.h"
#include "slipnav/perception/pipeline.h"
#include "voxel_grid.h"

namespace slipnav::perception::internal {

/// Edges in two steps, so that the costly one (a sweep over every voxel column) need not be
/// repeated when surfaces are dropped afterwards. From the voxel columns of each traversable
/// surface: the pairs of surfaces whose columns touch (within the neighbour radius, in XY), each
/// with an edge — the planes' intersection line where they meet, a step line fitted to the border
/// where they do not — and a pair where they meet; both boundary polygons are snapped onto each
/// edge line, so that SurfaceAt() switches at the edge. The border samples of each touching pair
/// of traversable surfaces (a < b):
struct Border {
  std::vector<Eigen::Vector2d> mid;     ///< midpoints of touching columns [m, world XY]
  std::vector<Eigen::Vector2d> side_b;  ///< the second surface's column centres
};
struct EdgeBorders {
  std::map<std::pair<std::int32_t, std::int32_t>, Border> borders;
  /// Per surface: it shared a voxel column with three other traversable surfaces. A column records
  /// three, so dropping a crowded surface could let a fourth one's samples in: then sample again.
  std::vector<char> crowded;
};
EdgeBorders SampleBorders(const VoxelGrid& g, const BigVector<std::int32_t>& voxel_surface, const PerceptionConfig& c,
                          const std::vector<maps::PlanarSurface>& surfaces);
/// Edges, pairs and snapping from the border samples; members_xy: per surface, its voxels' centroids
/// (world XY, sorted by x), which snapping keeps inside the boundary. *cut_area_m2: per surface,
/// the area its boundary would keep with the lines' reach snapped whatever voxels it leaves out —
/// below the minimum area, the surface is a sliver between two others.
void EdgesFromBorders(const EdgeBorders& b, const VoxelGrid& g, const PerceptionConfig& c,
                      const std::vector<std::vector<Eigen::Vector2d>>& members_xy,
                      std::vector<maps::PlanarSurface>* surfaces, std::vector<maps::Edge>* edges,
                      std::vector<maps::SurfacePair>* pairs, std::vector<double>* cut_area_m2);
/// The samples after dropping surfaces (remap[i] = new id, −1 dropped): exactly what SampleBorders
/// would give on the remapped labels, unless a dropped surface was crowded (then false).
bool RemapBorders(const std::vector<std::int32_t>& remap, EdgeBorders* b);

/// Area of a polygon on its plane [m²].
double PolygonArea3D(const std::vector<Eigen::Vector3d>& poly);

}  // namespace slipnav::perception::internal
