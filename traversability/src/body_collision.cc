// FCL box against fcl::OcTree.

#include "slipnav/traversability/body_collision.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

namespace slipnav::traversability {

namespace {

// The tree's leaves by columns of the xy grid of the tree's resolution: per column the z range its
// cells span and whether they fill it, the columns listed by tiles of kTile × kTile. A box disjoint
// from every column's range is free; one that overlaps a filled column's range (the range is then
// exactly the union of its cells) is in collision; FCL decides only the rest, a box near columns
// with holes (FCL's box-vs-tree query costs about 5 µs wherever it runs, and most of a map is free
// of obstacles). The tiles keep memory to the occupied columns: a scan's stray returns can spread
// its cells over hundreds of metres.
struct Column {
  double z_lo, z_hi;  ///< the range of its cells, padded [m]
  int i, j;           ///< its index in the grid
  bool filled;        ///< its cells fill [z_lo, z_hi]
};

struct Columns {
  static constexpr int kTile = 8;
  double res{0.05};
  Eigen::Vector2d origin{Eigen::Vector2d::Zero()};  ///< the grid's min corner [m]
  int nx{0}, ny{0};                                  ///< columns
  int tx{0}, ty{0};                                  ///< tiles
  std::vector<std::uint32_t> tile_begin;             ///< tx·ty + 1 offsets into `columns`, row-major in y
  std::vector<Column> columns;                       ///< the non-empty columns, tile by tile
};

enum class Overlap { kNone, kSome, kUndecided };

Columns MakeColumns(const octomap::OcTree& tree);
Overlap BoxAgainstColumns(const Columns& cols, const Eigen::Isometry3d& T_W_box, const Eigen::Vector3d& half);

}  // namespace

struct BodyCollision::Impl {
  std::shared_ptr<fcl::CollisionGeometryd> tree_geometry;
  std::shared_ptr<fcl::Boxd> box;
  std::unique_ptr<fcl::CollisionObjectd> tree_object;
  Columns columns;
};

namespace {

std::shared_ptr<const BodyCollision::Impl> Make(std::shared_ptr<octomap::OcTree> tree, const BodyBox& b);

}  // namespace

BodyBox BodyBoxFor(const slip::RobotModel& r) {
  BodyBox b;
  b.length_m = r.wheelbase_m() + 2.0 * r.wheel_radius_m;
  b.width_m = r.track_m;
  b.height_m = 0.25;
  b.clearance_m = 0.06;
  b.x_offset_m = 0.5 * (r.x_front_m - r.x_rear_m);
  return b;
}

BodyCollision::BodyCollision(const maps::OccupancyMap& occupancy, BodyBox box) : box_(box) {
  const double res = occupancy.resolution_m;
  if (!(res > 0.0) || !std::isfinite(res))
    throw std::invalid_argument("body collision: resolution " + std::to_string(res) + " m must be > 0");
  auto tree = std::make_shared<octomap::OcTree>(res);
  for (const auto& p : occupancy.occupied_W)
    tree->updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                     true, true);
  tree->updateInnerOccupancy();
  cells_ = occupancy.occupied_W.empty() ? 0 : tree->getNumLeafNodes();
  impl_ = Make(std::move(tree), box_);
}

namespace {

std::shared_ptr<const BodyCollision::Impl> Make(std::shared_ptr<octomap::OcTree> tree, const BodyBox& b) {
  auto impl = std::make_shared<BodyCollision::Impl>();
  impl->columns = MakeColumns(*tree);
  impl->tree_geometry = std::make_shared<fcl::OcTreed>(tree);
  impl->box = std::make_shared<fcl::Boxd>(b.length_m, b.width_m, b.height_m);
  impl->tree_object = std::make_unique<fcl::CollisionObjectd>(impl->tree_geometry);
  impl->tree_object->computeAABB();
  return impl;
}

// Padding of the columns' bounds, far below a cell and far above rounding [m].
constexpr double kPad_m = 1e-6;

Columns MakeColumns(const octomap::OcTree& tree) {
  Columns c;
  c.res = tree.getResolution();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const double h = 0.5 * it.getSize();
    lo = lo.cwiseMin(Eigen::Vector2d(it.getX() - h, it.getY() - h));
    hi = hi.cwiseMax(Eigen::Vector2d(it.getX() + h, it.getY() + h));
  }
  if (!(lo.x() <= hi.x())) return c;
  c.origin = lo;
  c.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / c.res)) + 1;
  c.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / c.res)) + 1;
  c.tx = (c.nx + Columns::kTile - 1) / Columns::kTile;
  c.ty = (c.ny + Columns::kTile - 1) / Columns::kTile;
  // Per column: its range and the count of its cells of one resolution (-1: a pruned leaf covers it).
  std::unordered_map<std::int64_t, std::pair<Column, int>> by_key;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const double h = 0.5 * it.getSize();
    const bool one_cell = std::abs(it.getSize() - c.res) < 1e-3 * c.res;
    // The columns whose centres the leaf's footprint holds (a pruned leaf spans several).
    const int i0 = std::max(0, static_cast<int>(std::ceil((it.getX() - h - lo.x()) / c.res - 0.5)));
    const int i1 = std::min(c.nx - 1, static_cast<int>(std::floor((it.getX() + h - lo.x()) / c.res - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((it.getY() - h - lo.y()) / c.res - 0.5)));
    const int j1 = std::min(c.ny - 1, static_cast<int>(std::floor((it.getY() + h - lo.y()) / c.res - 0.5)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        auto& [col, count] = by_key.try_emplace(static_cast<std::int64_t>(j) * c.nx + i,
            Column{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), i, j, false}, 0)
            .first->second;
        col.z_lo = std::min(col.z_lo, it.getZ() - h - kPad_m);
        col.z_hi = std::max(col.z_hi, it.getZ() + h + kPad_m);
        count = one_cell && count >= 0 ? count + 1 : -1;
      }
  }
  // Counting sort of the columns by tile.
  const auto tile_of = [&c](const Column& col) {
    return static_cast<std::size_t>(col.j / Columns::kTile) * c.tx + col.i / Columns::kTile;
  };
  c.tile_begin.assign(static_cast<std::size_t>(c.tx) * c.ty + 1, 0);
  for (const auto& [key, entry] : by_key) ++c.tile_begin[tile_of(entry.first) + 1];
  for (std::size_t t = 1; t < c.tile_begin.size(); ++t) c.tile_begin[t] += c.tile_begin[t - 1];
  c.columns.resize(by_key.size());
  std::vector<std::uint32_t> next(c.tile_begin.begin(), c.tile_begin.end() - 1);
  for (const auto& [key, entry] : by_key) {
    Column col = entry.first;
    col.filled = entry.second > 0 && std::abs((col.z_hi - col.z_lo - 2 * kPad_m) / c.res - entry.second) < 0.25;
    c.columns[next[tile_of(col)]++] = col;
  }
  return c;
}

// The signed gap between the box and an axis-aligned box (centre `cc`, half extents `ch`) along
// their best separating axis, of the 15 (> 0: disjoint; ≤ 0: overlapping).
double SeparatingGap(const Eigen::Matrix3d& R, const Eigen::Vector3d& half, const Eigen::Vector3d& d,
                     const Eigen::Vector3d& ch) {
  const Eigen::Matrix3d A = R.cwiseAbs();
  const Eigen::Vector3d d_box = R.transpose() * d;  // the offset in the box's frame
  double gap = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    gap = std::max(gap, std::abs(d[a]) - ch[a] - A.row(a).dot(half));       // the world axes
    gap = std::max(gap, std::abs(d_box[a]) - half[a] - A.col(a).dot(ch));  // the box's axes
  }
  for (int a = 0; a < 3; ++a)  // box axis a × world axis w, as in Gottschalk's OBB test
    for (int w = 0; w < 3; ++w) {
      const int w1 = (w + 1) % 3, w2 = (w + 2) % 3, a1 = (a + 1) % 3, a2 = (a + 2) % 3;
      const double len = std::hypot(R(w1, a), R(w2, a));
      if (len < 1e-9) continue;  // parallel axes: covered by the face axes
      const double dist = std::abs(d[w2] * R(w1, a) - d[w1] * R(w2, a));
      const double r_cell = ch[w1] * A(w2, a) + ch[w2] * A(w1, a);
      const double r_box = half[a1] * A(w, a2) + half[a2] * A(w, a1);
      gap = std::max(gap, (dist - r_cell - r_box) / len);
    }
  return gap;
}

// The box (half extents `half` in its own frame) against the columns under its world bounding
// box: kNone where each column's range is separated from it, kSome where a filled column's range
// overlaps it, kUndecided where only columns with holes may.
Overlap BoxAgainstColumns(const Columns& cols, const Eigen::Isometry3d& T_W_box, const Eigen::Vector3d& half) {
  if (cols.columns.empty()) return Overlap::kNone;
  const Eigen::Matrix3d& R = T_W_box.linear();
  const Eigen::Vector3d c = T_W_box.translation();
  const Eigen::Vector3d ext = R.cwiseAbs() * half;  // the world bounding box's half extents
  const auto index = [&cols](double v, double origin) { return static_cast<int>(std::floor((v - origin) / cols.res)); };
  const int i0 = std::max(0, index(c.x() - ext.x() - kPad_m, cols.origin.x()));
  const int i1 = std::min(cols.nx - 1, index(c.x() + ext.x() + kPad_m, cols.origin.x()));
  const int j0 = std::max(0, index(c.y() - ext.y() - kPad_m, cols.origin.y()));
  const int j1 = std::min(cols.ny - 1, index(c.y() + ext.y() + kPad_m, cols.origin.y()));
  if (i0 > i1 || j0 > j1) return Overlap::kNone;
  const double hr = 0.5 * cols.res + kPad_m;
  Overlap out = Overlap::kNone;
  for (int tj = j0 / Columns::kTile; tj <= j1 / Columns::kTile; ++tj)
    for (int ti = i0 / Columns::kTile; ti <= i1 / Columns::kTile; ++ti) {
      const std::size_t t = static_cast<std::size_t>(tj) * cols.tx + ti;
      for (std::uint32_t k = cols.tile_begin[t]; k < cols.tile_begin[t + 1]; ++k) {
        const Column& col = cols.columns[k];
        if (col.i < i0 || col.i > i1 || col.j < j0 || col.j > j1) continue;
        if (col.z_lo > c.z() + ext.z() || col.z_hi < c.z() - ext.z()) continue;
        const Eigen::Vector3d cc(cols.origin.x() + (col.i + 0.5) * cols.res, cols.origin.y() + (col.j + 0.5) * cols.res,
                                 0.5 * (col.z_lo + col.z_hi));
        if (SeparatingGap(R, half, cc - c, Eigen::Vector3d(hr, hr, 0.5 * (col.z_hi - col.z_lo))) > 0.0) continue;
        if (col.filled) return Overlap::kSome;
        out = Overlap::kUndecided;
      }
    }
  return out;
}

}  // namespace

Eigen::Isometry3d BodyCollision::BoxPose(const Eigen::Vector3d& on_plane_W, const Eigen::Vector3d& n_W,
                                         double yaw_rad) const {
  const Eigen::Vector3d n = n_W.normalized();
  const Eigen::Vector3d h(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Eigen::Vector3d x = (h - h.dot(n) * n).normalized();
  const Eigen::Vector3d y = n.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = n;
  T.translation() = on_plane_W + box_.x_offset_m * x + (box_.clearance_m + 0.5 * box_.height_m) * n;
  return T;
}

bool BodyCollision::InCollision(const Eigen::Isometry3d& T_W_box) const {
  if (cells_ == 0) return false;
  const Eigen::Vector3d half(0.5 * box_.length_m, 0.5 * box_.width_m, 0.5 * box_.height_m);
  const Overlap o = BoxAgainstColumns(impl_->columns, T_W_box, half);
  if (o != Overlap::kUndecided) return o == Overlap::kSome;
  // A collision object per query: the shared tree object is only read, so queries are thread safe.
  const fcl::CollisionObjectd body(impl_->box, T_W_box);
  fcl::CollisionRequestd request;  // one contact is enough
  fcl::CollisionResultd result;
  fcl::collide(&body, impl_->tree_object.get(), request, result);
  return result.isCollision();
}

}  // namespace slipnav::traversability
