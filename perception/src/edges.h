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
// An edge line as one of its two surfaces snaps onto it: the line (p, u) over [t0, t1], the reach
// across it on the surface's own side (near_m) and on the other's (other_reach), and which side of
// the line is the surface's own (`own_side`, the sign of u × (q − p) there).
struct SnapLine {
  Eigen::Vector2d p, u;
  double t0, t1, near_m, other_reach, own_side;
};

// An edge of a pair of surfaces, whether it is where they meet, and the lines its two surfaces
// (edge.surface1, edge.surface2) snap onto.
struct PairEdge {
  maps::Edge edge;
  bool meets;
  SnapLine line_a, line_b;
};

/// What one EdgesFromBorders call found, for the next after surfaces are dropped: a pair's edges
/// depend on its border samples and its two planes only (and on the risers, which are never
/// slivers), and a surface's snapped boundary on its own boundary, voxels and lines only.
struct EdgeMemo {
  bool valid{false};
  std::vector<std::pair<std::int32_t, std::int32_t>> pair;  ///< the borders' pairs, in their order
  std::vector<Border> samples;                              ///< each pair's border samples
  std::vector<std::vector<PairEdge>> found;                 ///< ... and its edges
  std::vector<std::vector<SnapLine>> lines;                 ///< per surface, the lines it snapped onto
  std::vector<std::vector<Eigen::Vector3d>> boundary_W, cut;  ///< ... and the boundaries they gave
};
/// The memo with surfaces dropped (remap[i] = new id, −1 dropped); invalid where a dropped surface
/// could have changed an edge of the others.
void RemapEdgeMemo(const std::vector<std::int32_t>& remap, const std::vector<maps::PlanarSurface>& before,
                   EdgeMemo* memo);

/// Edges, pairs and snapping from the border samples; members_xy: per surface, its voxels' centroids
/// (world XY, sorted by x), which snapping keeps inside the boundary. *cut_area_m2: per surface,
/// the area its boundary would keep with the lines' reach snapped whatever voxels it leaves out —
/// below the minimum area, the surface is a sliver between two others. `memo` (optional): where
/// valid, what a call on the same samples found before surfaces were dropped (RemapEdgeMemo),
/// taken instead of computed again wherever it is the same; then what this call found.
void EdgesFromBorders(const EdgeBorders& b, const VoxelGrid& g, const PerceptionConfig& c,
                      const std::vector<std::vector<Eigen::Vector2d>>& members_xy,
                      std::vector<maps::PlanarSurface>* surfaces, std::vector<maps::Edge>* edges,
                      std::vector<maps::SurfacePair>* pairs, std::vector<double>* cut_area_m2,
                      EdgeMemo* memo = nullptr);
/// The samples after dropping surfaces (remap[i] = new id, −1 dropped): exactly what SampleBorders
/// would give on the remapped labels, unless a dropped surface was crowded (then false).
bool RemapBorders(const std::vector<std::int32_t>& remap, EdgeBorders* b);

/// Area of a polygon on its plane [m²].
double PolygonArea3D(const std::vector<Eigen::Vector3d>& poly);

}  // namespace slipnav::perception::internal
