#pragma once
// Normals, region growing, refits and merging over the shared voxel grid.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <numeric>
#include <vector>

#include "slipnav/perception/pipeline.h"
#include "voxel_grid.h"

namespace slipnav::perception::internal {

/// A voxel's normal from its neighbourhood, compact (the pipeline keeps one per voxel, 16 B): a
/// neighbourhood that fixes no plane has a negative curvature.
struct VoxelNormal {
  Eigen::Vector3f n{Eigen::Vector3f::UnitZ()};
  float curvature{-1.0f};
  bool valid() const { return curvature >= 0.0f; }
  double Curvature() const { return curvature; }
};
/// The voxel normal of a neighbourhood's fit; invalid where the fit is.
inline VoxelNormal NormalOf(const PlaneFit& f) {
  return f.valid ? VoxelNormal{f.n.cast<float>(), static_cast<float>(f.Curvature())} : VoxelNormal{};
}

/// Disjoint sets of region ids (path halving); a set's representative is its lowest id.
struct UnionFind {
  std::vector<std::int32_t> p;
  explicit UnionFind(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  std::int32_t Find(std::int32_t x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void Unite(std::int32_t a, std::int32_t b) {
    a = Find(a);
    b = Find(b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  }
};

/// The unsigned angle between two normals (of either sign) [rad].
double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
/// A voxel's moments with its neighbours' (its neighbourhood, as the normals see it), without friction.
Moments NeighbourhoodMoments(const VoxelGrid& g, std::int32_t v);

struct Regions {
  BigVector<char> outlier;          ///< per voxel
  BigVector<VoxelNormal> voxel_fit;  ///< per voxel: the normal of its neighbourhood
  BigVector<std::int32_t> label;    ///< per voxel: region, −1 none
  std::vector<PlaneFit> plane;        ///< per region (grid coordinates)
  std::vector<Moments> moments;       ///< per region
};

/// Outliers: voxels with fewer than outlier_min_neighbours neighbours or min_points_per_voxel
/// points. Returns how many.
std::size_t MarkOutliers(const VoxelGrid& g, const PerceptionConfig& c, Regions* r);
/// The normals of the voxels that are no outliers, from their neighbourhood moments. `only`
/// (optional): the normals are computed for the voxels it marks, the others keep theirs (an
/// outlier's cleared) — where r->voxel_fit holds them from the same lists.
void ComputeNormals(const VoxelGrid& g, const PerceptionConfig& c, Regions* r, const std::vector<char>* only = nullptr);
/// Region growing from the flattest seeds, against each region's running plane.
void GrowRegions(const VoxelGrid& g, const PerceptionConfig& c, Regions* r);
/// Reassigns voxels to the best-fitting nearby plane and refits, `refine_iterations` times.
void RefineRegions(const VoxelGrid& g, const PerceptionConfig& c, Regions* r);
/// Two regions a < b whose voxels are neighbours, and how many neighbour links join them.
struct RegionTouch {
  std::int32_t a, b, links;
  bool operator==(const RegionTouch& o) const { return a == o.a && b == o.b && links == o.links; }
};
/// Every pair of touching regions, in order of (a, b): region by region on `threads` threads (0: one
/// per core) with `on_threads`, else in one pass over the voxels. The same pairs either way.
std::vector<RegionTouch> TouchingRegions(const VoxelGrid& g, const Regions& r, int threads, bool on_threads);
/// Merges adjacent near-coplanar regions, then renumbers regions 0..n−1 (largest first).
void MergeRegions(const VoxelGrid& g, const PerceptionConfig& c, Regions* r);
/// Dissolves regions (smallest first) whose voxels nearly all fit a larger touching region's plane
/// within assign_rms_m (the strips that growing leaves along an edge), then reassigns and refits.
void AbsorbRegions(const VoxelGrid& g, const PerceptionConfig& c, Regions* r);
/// Final refit of each region from its core: without the voxels that also fit a touching region's
/// plane within assign_rms_m (near a shallow edge a band of them would pull the two normals
/// together). Labels are kept. Falls back to all voxels when the core holds under half the points.
/// `beside` (optional): work one of the threads does first, while the others refit; it must not
/// read r's planes or moments.
void RefitCores(const VoxelGrid& g, const PerceptionConfig& c, Regions* r, const std::function<void()>& beside = {});
/// Whether every voxel's neighbour list holds its 26 neighbours (the neighbourhood reaches √3
/// cells, and the lists are there).
bool ListsHoldTheBlocks(const VoxelGrid& g, const PerceptionConfig& c);
/// The 26-connected component of unlabelled voxels that are no outliers from v0, in the order of a
/// depth-first search (marking them seen); through the neighbour lists where `in_lists`
/// (ListsHoldTheBlocks()), else through the grid's blocks, the same component in the same order.
/// `queue` is scratch, kept by the caller across components (most are a voxel or two).
void UnlabelledComponent(const VoxelGrid& g, const Regions& r, std::int32_t v0, bool in_lists, BigVector<char>* seen,
                         std::vector<std::int32_t>* comp, std::vector<std::int32_t>* queue);

/// The 26-connected sets of voxels that no region took (outliers aside) which FindThinObstacleSets()
/// left whole, each as its voxels in the order a search from its first voxel visits them.
struct UnlabelledSets {
  std::vector<std::int32_t> voxels;
  std::vector<std::size_t> start;  ///< set k: voxels[start[k] .. start[k + 1]); its first voxel is its least
};
/// Obstacle faces too thin for the neighbourhood normals (a 0.1 m riser is two or three voxels tall,
/// every one of them within a neighbourhood of the floors): each connected set of voxels that no
/// region took, at least thin_obstacle_min_voxels, whose plane (refitted without the voxels off it)
/// is steeper than obstacle_slope within assign_rms_m. Face k is the voxels
/// voxels[start[k] .. start[k + 1]) with its plane and moments, not yet labelled
/// (AddThinObstacles() makes them regions).
struct ThinObstacles {
  std::vector<std::int32_t> voxels;
  std::vector<std::size_t> start{0};
  std::vector<PlaneFit> plane;
  std::vector<Moments> moments;
};
/// It reads r's labels and outliers only, so that it may run beside a stage that refits the regions.
ThinObstacles FindThinObstacleSets(const VoxelGrid& g, const PerceptionConfig& c, const Regions& r,
                                   UnlabelledSets* left_whole = nullptr);
/// Makes the faces regions, labelled after the regions r has.
void AddThinObstacles(const ThinObstacles& faces, Regions* r);
/// Rough ground: each 26-connected set of the voxels no region took, at least rough_min_voxels,
/// whose plane is no steeper than obstacle_slope and fits them within rough_max_rms_m becomes a
/// region (its plane's RMS, the surface's fit_rms_m, is its roughness). `whole`: the sets that
/// FindThinObstacleSets() left whole, taken as they are instead of searched again.
void FindRoughGround(const VoxelGrid& g, const PerceptionConfig& c, Regions* r, const UnlabelledSets* whole = nullptr);
/// Planes within vertical_snap of vertical are made vertical (the normal's horizontal part, through
/// the same centroid): in a levelled cloud such a face is a wall, a riser or a kerb, and its points
/// (a few voxels tall, seen at a grazing angle) resolve its tilt worse than that.
void SnapVerticalObstacles(const PerceptionConfig& c, Regions* r);
/// Refits every region from its voxels' moments, on `threads` threads (0: one per core).
void RefitRegions(const VoxelGrid& g, Regions* r, int threads);

}  // namespace slipnav::perception::internal
