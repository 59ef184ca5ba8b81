#pragma once
// Adjacency, edges and surface pairs between the traversable surfaces.

#include <vector>

#include "slipnav/maps/terrain_map.h"
#include "slipnav/perception/pipeline.h"
#include "voxel_grid.h"

namespace slipnav::perception::internal {

/// From the voxel columns of each traversable surface: the pairs of surfaces whose columns touch
/// (within the neighbour radius, in XY), each with an edge — the planes' intersection line where
/// they meet, a step line fitted to the border where they do not — and a pair where they meet.
/// Snaps both boundary polygons onto each edge line, so that SurfaceAt() switches at the edge.
void BuildEdges(const VoxelGrid& g, const std::vector<std::int32_t>& voxel_surface, const PerceptionConfig& c,
                std::vector<maps::PlanarSurface>* surfaces, std::vector<maps::Edge>* edges,
                std::vector<maps::SurfacePair>* pairs);

/// Area of a polygon on its plane [m²].
double PolygonArea3D(const std::vector<Eigen::Vector3d>& poly);

}  // namespace slipnav::perception::internal
