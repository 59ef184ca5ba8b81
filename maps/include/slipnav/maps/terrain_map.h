#pragma once
/// @file
/// The terrain map: planar surfaces, the edges between them and the surface pairs a wheeled robot
/// can straddle — what perception writes and traversability reads. World frame W: Z up, the frame
/// of the cloud once levelled (docs/slip-model.md §2.1); metres, radians. Depends on Eigen only.
///
/// Queries are answered through a 2.5D index: a grid over the XY footprint of the surfaces whose
/// cells list the surfaces that overlap them, so that "which surface is under (x, y)" is one cell
/// lookup plus an exact point-in-polygon test against one or two candidates.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace slipnav::maps {

using SurfaceId = std::int32_t;  ///< index into TerrainMap::surfaces()
using EdgeId = std::int32_t;     ///< index into TerrainMap::edges()
inline constexpr SurfaceId kNoSurface = -1;

/// A planar surface: the plane n·p + d = 0 and its boundary polygon.
struct PlanarSurface {
  Eigen::Vector3d n_W{Eigen::Vector3d::UnitZ()};  ///< unit normal in W, pointing out of the ground (n_z ≥ 0)
  double offset_m{0.0};                           ///< d of n·p + d = 0 [m]
  std::vector<Eigen::Vector3d> boundary_W;        ///< polygon on the plane, counter-clockwise seen from above [m]
  double area_m2{0.0};                            ///< area of the boundary polygon (on the plane) [m²]
  std::int64_t inlier_count{0};                   ///< points of the cloud fitted (0 for analytic scenes, and for a ring gap's ramp)
  double fit_rms_m{0.0};                          ///< RMS of the point-to-plane distances [m]
  Eigen::Matrix3d normal_covariance{Eigen::Matrix3d::Zero()};  ///< covariance of n_W [1]
  double mu_s{0.6};                               ///< static friction coefficient [1]
  bool traversable{true};                         ///< false: an obstacle (near-vertical, or marked so)

  /// Height of the plane at (x, y) [m]; undefined for a vertical plane (n_z = 0).
  double HeightAt(double x, double y) const { return -(n_W.x() * x + n_W.y() * y + offset_m) / n_W.z(); }
  /// Inclination θ: angle between the normal and the vertical [rad].
  double InclinationRad() const;
};

/// How two adjacent surfaces meet along an edge.
enum class EdgeShape {
  kConvex,   ///< the ground bends down across the edge (a ridge, the top of a ramp)
  kConcave,  ///< the ground bends up (a valley, the foot of a ramp)
  kStep,     ///< the surfaces do not meet: a height jump of step_height_m
};

/// An edge between two adjacent surfaces.
struct Edge {
  Eigen::Vector3d a_W{Eigen::Vector3d::Zero()}, b_W{Eigen::Vector3d::Zero()};  ///< 3D segment [m]
  SurfaceId surface1{kNoSurface}, surface2{kNoSurface};
  double dihedral_rad{0.0};  ///< angle between the two normals [rad], in [0, π]
  EdgeShape shape{EdgeShape::kConvex};
  double step_height_m{0.0};  ///< |height difference| across the edge where the surfaces do not meet [m]
};

/// Two surfaces a robot can straddle, with the edge it crosses between them.
struct SurfacePair {
  SurfaceId surface1{kNoSurface}, surface2{kNoSurface};
  EdgeId edge{-1};
};

/// A friction region: surfaces whose centroid lies inside `polygon_xy` get `mu_s`.
struct FrictionRegion {
  std::string name;
  double mu_s{0.6};
  std::vector<Eigen::Vector2d> polygon_xy;  ///< [m], any orientation
};

/// Friction labels: a default μs and polygons with their own (later ones win).
struct FrictionLabels {
  double default_mu_s{0.6};
  std::vector<FrictionRegion> regions;
};

/// Settings of the 2.5D index.
struct IndexOptions {
  double resolution_m{0.05};  ///< cell size [m]
  double min_normal_z{0.2};   ///< surfaces steeper than acos(min_normal_z) are not "under" any point
};

/// The terrain map. Immutable after construction (thread-safe queries).
class TerrainMap {
 public:
  TerrainMap() = default;
  /// Builds the index. @throws std::invalid_argument naming the surface or edge that is malformed
  /// (non-unit normal, fewer than 3 boundary points, ids out of range, non-finite values).
  TerrainMap(std::vector<PlanarSurface> surfaces, std::vector<Edge> edges, std::vector<SurfacePair> pairs,
             IndexOptions index = {}, const Eigen::Vector3d& frame_origin_m = Eigen::Vector3d::Zero());

  /// The same map as `TerrainMap(surfaces, edges, pairs, index, frame_origin_m)`, built in this
  /// map's memory: the index's arrays keep their pages, so that a map rebuilt for every scan of a
  /// stream costs no fresh memory. The index is built on `threads` threads (0: one per core), the
  /// same index for any count. @throws as the constructor; this map is then empty.
  void Assign(std::vector<PlanarSurface> surfaces, std::vector<Edge> edges, std::vector<SurfacePair> pairs,
              IndexOptions index = {}, const Eigen::Vector3d& frame_origin_m = Eigen::Vector3d::Zero(),
              int threads = 1);
  /// An empty map (no surface anywhere) that keeps its index's memory for Assign().
  void Clear();

  const std::vector<PlanarSurface>& surfaces() const { return surfaces_; }
  const std::vector<Edge>& edges() const { return edges_; }
  const std::vector<SurfacePair>& pairs() const { return pairs_; }
  const IndexOptions& index_options() const { return index_; }
  /// The shift subtracted from the recording's coordinates before the map was made from them (a
  /// georeferenced cloud's round origin; zero for most maps) [m]: the map's frame is the recording's
  /// frame moved by it (and levelled).
  const Eigen::Vector3d& frame_origin_m() const { return frame_origin_m_; }

  /// XY bounds of all surfaces [m]: min and max corner.
  Eigen::Vector2d min_xy() const { return origin_; }
  Eigen::Vector2d max_xy() const { return max_xy_; }

  /// The surface under (x, y): the highest non-vertical surface whose boundary contains the point,
  /// or kNoSurface (outside the map, over a gap). O(1): one cell, one or two polygon tests.
  SurfaceId SurfaceAt(double x, double y) const;
  /// Height of the surface under (x, y) [m], or nullopt where SurfaceAt() finds none.
  std::optional<double> HeightAt(double x, double y) const;
  /// SurfaceAt() for each point (x, y) of `points_xy` (2 × N), into `out` (resized to N).
  void SurfacesAt(const Eigen::Matrix2Xd& points_xy, std::vector<SurfaceId>* out) const;
  /// The edges whose XY projection the segment from `a` to `b` crosses, each once, in no order.
  std::vector<EdgeId> EdgesCrossed(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  /// Sets every surface's μs to `default_mu_s`, then, region by region (later regions win), to the
  /// region's μs where the surface's centroid lies inside it.
  void ApplyFriction(double default_mu_s, const std::vector<FrictionRegion>& regions);

 private:
  void Validate() const;
  void BuildIndex(int threads);
  bool CellOf(double x, double y, int* ix, int* iy) const;

  std::vector<PlanarSurface> surfaces_;
  std::vector<Edge> edges_;
  std::vector<SurfacePair> pairs_;
  IndexOptions index_{};
  Eigen::Vector3d frame_origin_m_{Eigen::Vector3d::Zero()};
  Eigen::Vector2d origin_{Eigen::Vector2d::Zero()}, max_xy_{Eigen::Vector2d::Zero()};
  int nx_{0}, ny_{0};
  // Compressed lists per cell of the index, over tiles of kTile × kTile cells: only the tiles that
  // hold entries have their cells' starts, so that a wide map whose surfaces cover little of its
  // extent (a scan's few far returns) keeps a small index. Cell (ix, iy) of a listed tile lists
  // values[start[s] .. start[s + 1]) for its slot s = tile_slot[tile] + its place in the tile.
  struct CellLists {
    static constexpr int kTile = 16;
    int tiles_x{0};
    std::vector<std::int32_t> tile_slot;  // per tile: its first slot, or −1 (no entries)
    std::vector<std::int32_t> start;      // per slot, and the number of values at the end
    std::vector<std::int32_t> values;
    /// The values of cell (ix, iy), inside the grid: [*begin, *end) of `values`.
    void Range(int ix, int iy, std::int32_t* begin, std::int32_t* end) const {
      const std::int32_t slot0 = tile_slot[static_cast<std::size_t>(iy / kTile) * tiles_x + ix / kTile];
      if (slot0 < 0) {
        *begin = *end = 0;
        return;
      }
      const std::size_t s = static_cast<std::size_t>(slot0) + (iy % kTile) * kTile + ix % kTile;
      *begin = start[s];
      *end = start[s + 1];
    }
    struct Entry {
      std::int32_t cell, value;  ///< cell iy · nx + ix
    };
    /// From the entries of an nx × ny grid (taken, left empty): each cell's values in their order.
    void Build(int nx, int ny, std::vector<Entry>* found);
    void Clear();
  };
  // Surfaces: 2·id + 1 where the cell lies wholly inside the surface (no polygon test), 2·id otherwise.
  CellLists cell_surfaces_;
  CellLists cell_edges_;
};

/// What a TerrainMap is built from, before its index is: plain data.
struct TerrainMapParts {
  std::vector<PlanarSurface> surfaces;
  std::vector<Edge> edges;
  std::vector<SurfacePair> pairs;
  IndexOptions index;
  Eigen::Vector3d frame_origin_m{Eigen::Vector3d::Zero()};
};

/// The part of `map` a tile needs: the surfaces whose boundary's XY bounding box meets `box_xy`
/// (whole, with their ids renumbered in their order), the edges and pairs between two of them, and
/// the same index options. Within `box_xy`, SurfaceAt() and HeightAt() answer as on `map`.
TerrainMap CropTerrainMap(const TerrainMap& map, const Eigen::AlignedBox2d& box_xy);
/// The parts of CropTerrainMap(), without building the crop's index (for a tile that is only
/// written out, to be read where it is evaluated).
TerrainMapParts CropTerrainMapParts(const TerrainMap& map, const Eigen::AlignedBox2d& box_xy);

/// Area-weighted centroid of a planar polygon [m].
Eigen::Vector3d PolygonCentroid(const std::vector<Eigen::Vector3d>& polygon_W);
/// Point-in-polygon test on the XY projection (even-odd rule; boundary points count as inside).
bool ContainsXY(const std::vector<Eigen::Vector3d>& polygon_W, double x, double y);
/// Distance in XY from (x, y) to the polygon's boundary [m].
double DistanceToBoundaryXY(const std::vector<Eigen::Vector3d>& polygon_W, double x, double y);
/// DistanceToBoundaryXY(polygon_W, x, y) <= d, without the distance to the edges that are
/// farther than d by their bounding boxes.
bool NearBoundaryXY(const std::vector<Eigen::Vector3d>& polygon_W, double x, double y, double d);

}  // namespace slipnav::maps
