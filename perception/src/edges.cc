// Edges between traversable surfaces.

#include "edges.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "slipnav/common/parallel.h"

namespace slipnav::perception::internal {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Whether a horizontal ray from m towards +x crosses the segment ab (the crossing rule of
// maps::ContainsXY).
bool RayCrosses(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& m) {
  return (a.y() > m.y()) != (b.y() > m.y()) && m.x() < (b.x() - a.x()) * (m.y() - a.y()) / (b.y() - a.y()) + a.x();
}

// Whether moving vertex i of `poly` to q leaves every one of `members` (world XY, sorted by x)
// that the polygon holds inside it. Only the two sides at vertex i change: a member changes sides
// of the polygon exactly when a ray from it crosses an odd number of the two old and two new
// sides, so only those (in their bounding box) are tested further.
bool KeepsMembers(const std::vector<Eigen::Vector3d>& poly, std::size_t i, const Eigen::Vector2d& q,
                  const std::vector<Eigen::Vector2d>& members) {
  const std::size_t n = poly.size();
  const Eigen::Vector2d prev = poly[(i + n - 1) % n].head<2>(), old = poly[i].head<2>(), next = poly[(i + 1) % n].head<2>();
  const Eigen::Vector2d lo = prev.cwiseMin(next).cwiseMin(old).cwiseMin(q);
  const Eigen::Vector2d hi = prev.cwiseMax(next).cwiseMax(old).cwiseMax(q);
  auto it = std::lower_bound(members.begin(), members.end(), lo.x(),
                             [](const Eigen::Vector2d& m, double x) { return m.x() < x; });
  for (; it != members.end() && it->x() <= hi.x(); ++it) {
    const Eigen::Vector2d& m = *it;
    if (m.y() < lo.y() || m.y() > hi.y()) continue;
    const bool before = RayCrosses(prev, old, m) != RayCrosses(old, next, m);
    const bool after = RayCrosses(prev, q, m) != RayCrosses(q, next, m);
    if (before != after && maps::ContainsXY(poly, m.x(), m.y())) return false;
  }
  return true;
}

// A vertex of a boundary and the point of the line it moves to.
struct Move {
  std::size_t vertex;
  Eigen::Vector2d to;
};

// The moves that snap boundary `poly` onto the line: the vertices within [t0 − m, t1 + m] along it
// and near_m across, those on the other surface's side (the closing's overshoot) and those on the
// own side up to half of the surface's extent from the line — a strip thinner than twice near_m
// along the edge (a ring arc between two others) moves its near side to the line, not its far
// side too. Each vertex's move depends on the line and the vertex alone.
// Written to *moves, which the caller keeps across lines (a boundary is snapped onto each of its
// lines in turn: thousands of small vectors otherwise, whose allocations two threads contend for).
void SnapMoves(const std::vector<Eigen::Vector3d>& poly, const SnapLine& l, std::vector<Move>* moves) {
  auto along_across = [&](const Eigen::Vector3d& v) {
    const Eigen::Vector2d q = v.head<2>() - l.p;
    return std::pair{q.dot(l.u), l.own_side * (l.u.x() * q.y() - l.u.y() * q.x())};
  };
  double extent = 0.0;  // how far the surface reaches from the line on its own side, along the edge
  for (const auto& v : poly) {
    const auto [t, off] = along_across(v);
    if (t >= l.t0 - l.near_m && t <= l.t1 + l.near_m) extent = std::max(extent, off);
  }
  const double own_reach = std::min(l.near_m, 0.5 * extent);
  moves->clear();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto [t, off] = along_across(poly[i]);
    const double reach_along = off < 0.0 ? l.other_reach : l.near_m;
    if (off > own_reach || off < -l.other_reach || t < l.t0 - reach_along || t > l.t1 + reach_along) continue;
    moves->push_back({i, l.p + t * l.u});
  }
}

// Applies `moves` to boundary `poly` of surface s, in order. With `members` (s's voxels, world XY
// sorted by x), a move that would leave one of them outside is refused (to *refused): the line,
// from the planes or from border samples up to a few voxels across, can lie inside observed
// ground, and the map must not lose ground the sensor saw. Whether a vertex moved.
bool ApplyMoves(const maps::PlanarSurface& s, const std::vector<Move>& moves, const std::vector<Eigen::Vector2d>* members,
                std::vector<Eigen::Vector3d>* poly, std::vector<Move>* refused) {
  bool moved = false;
  for (const Move& m : moves) {
    Eigen::Vector3d& v = (*poly)[m.vertex];
    if ((v.head<2>() - m.to).squaredNorm() == 0.0) continue;  // on the line already
    if (members && !KeepsMembers(*poly, m.vertex, m.to, *members)) {
      refused->push_back(m);
      continue;
    }
    v = Eigen::Vector3d(m.to.x(), m.to.y(), s.HeightAt(m.to.x(), m.to.y()));
    moved = true;
  }
  return moved;
}

// Drops repeated vertices (moved onto the same point of a line); `clean` is the caller's scratch.
// Once it has run, it changes nothing more until a vertex moves.
void DropRepeated(std::vector<Eigen::Vector3d>* poly, std::vector<Eigen::Vector3d>* clean) {
  clean->clear();
  for (const auto& v : *poly)
    if (clean->empty() || (clean->back() - v).norm() > 1e-9) clean->push_back(v);
  while (clean->size() > 1 && (clean->front() - clean->back()).norm() <= 1e-9) clean->pop_back();
  if (clean->size() >= 3 && clean->size() < poly->size()) poly->assign(clean->begin(), clean->end());
}

// The XY projection of the line where two planes meet, through its point nearest `near_W`: false
// when the planes are within asin(min_sin) of parallel or the line is vertical.
bool IntersectionXY(const maps::PlanarSurface& s1, const maps::PlanarSurface& s2, const Eigen::Vector3d& near_W,
                    double min_sin, Eigen::Vector2d* p, Eigen::Vector2d* u) {
  Eigen::Vector3d dir = s1.n_W.cross(s2.n_W);
  if (!(dir.norm() > min_sin)) return false;
  dir.normalize();
  if (std::hypot(dir.x(), dir.y()) <= 1e-6) return false;
  Eigen::Matrix3d A;
  A.row(0) = s1.n_W.transpose();
  A.row(1) = s2.n_W.transpose();
  A.row(2) = dir.transpose();
  const Eigen::Vector3d p3 = A.colPivHouseholderQr().solve(Eigen::Vector3d(-s1.offset_m, -s2.offset_m, dir.dot(near_W)));
  if (!p3.allFinite()) return false;
  *p = p3.head<2>();
  *u = dir.head<2>().normalized();
  return true;
}

// The near-vertical obstacle faces a step's edge may lie on top of.
bool IsRiser(const maps::PlanarSurface& o) {
  return !o.traversable && std::abs(o.n_W.z()) <= 0.3 && !o.boundary_W.empty();
}

bool SameLines(const std::vector<SnapLine>& a, const std::vector<SnapLine>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const SnapLine& x, const SnapLine& y) {
    return x.p == y.p && x.u == y.u && x.t0 == y.t0 && x.t1 == y.t1 && x.near_m == y.near_m &&
           x.other_reach == y.other_reach && x.own_side == y.own_side;
  });
}

}  // namespace

double PolygonArea3D(const std::vector<Eigen::Vector3d>& poly) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) a += poly[i].cross(poly[(i + 1) % poly.size()]);
  return 0.5 * a.norm();
}

EdgeBorders SampleBorders(const VoxelGrid& g, const BigVector<std::int32_t>& voxel_surface, const PerceptionConfig& c,
                          const std::vector<maps::PlanarSurface>& surfaces) {
  EdgeBorders out;
  out.crowded.assign(surfaces.size(), 0);
  // Columns: XY cell → up to three traversable surfaces with voxels in it. The voxels are sorted by
  // (ix, iy, iz), so a column's voxels are a run and the columns come out sorted.
  BigVector<Eigen::Vector2i> col_xy;
  // Up to kSlots surfaces per column (a step's sliver shares columns with the surfaces on both sides).
  constexpr int kSlots = 3;
  BigVector<std::array<std::int32_t, kSlots>> col_surf;
  // Per column and surface: Σx, Σy (from the column's corner, in floats: 36 B a column, where the
  // field's millions of columns made these sums the edge stage's largest array) and the point
  // count, so that border samples sit where the points are, not on the cell lattice.
  BigVector<std::array<Eigen::Vector3f, kSlots>> col_sum;
  // The columns of runs of whole x rows of voxels on threads: each run's columns counted, then
  // written from its first slot on, the same columns as one pass over the voxels.
  constexpr std::size_t kRunVoxels = 1 << 15;
  std::vector<std::size_t> run_first{0};
  while (run_first.back() < g.Size()) {
    std::size_t e = std::min(run_first.back() + kRunVoxels, g.Size());
    while (e < g.Size() && g.ijk[e].x() == g.ijk[e - 1].x()) ++e;
    run_first.push_back(e);
  }
  const auto voxel_runs = static_cast<std::int64_t>(run_first.size() - 1);
  auto on_ground = [&](std::size_t v) { return voxel_surface[v] >= 0 && surfaces[voxel_surface[v]].traversable; };
  std::vector<std::int32_t> run_columns(run_first.size(), 0);
  ParallelFor(voxel_runs, ThreadCount(c.threads), [&](std::int64_t run, int) {
    Eigen::Vector2i last(0, 0);
    std::int32_t n = 0;
    for (std::size_t v = run_first[run]; v < run_first[run + 1]; ++v) {
      if (!on_ground(v)) continue;
      const Eigen::Vector2i xy(g.ijk[v].x(), g.ijk[v].y());
      if (n == 0 || xy != last) ++n;
      last = xy;
    }
    run_columns[run + 1] = n;
  });
  for (std::size_t k = 1; k < run_columns.size(); ++k) run_columns[k] += run_columns[k - 1];
  col_xy.resize(static_cast<std::size_t>(run_columns.back()));
  col_surf.resize(col_xy.size());
  col_sum.resize(col_xy.size());
  std::vector<std::vector<std::int32_t>> crowded(static_cast<std::size_t>(voxel_runs));
  ParallelFor(voxel_runs, ThreadCount(c.threads), [&](std::int64_t run, int) {
    std::int32_t col = run_columns[run] - 1;
    for (std::size_t v = run_first[run]; v < run_first[run + 1]; ++v) {
      if (!on_ground(v)) continue;
      const std::int32_t s = voxel_surface[v];
      if (col < run_columns[run] || col_xy[col] != Eigen::Vector2i(g.ijk[v].x(), g.ijk[v].y())) {
        ++col;
        col_xy[col] = Eigen::Vector2i(g.ijk[v].x(), g.ijk[v].y());
        col_surf[col] = {s, -1, -1};
        col_sum[col] = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
      }
      auto& cs = col_surf[col];
      int slot = -1;
      for (int i = 0; i < kSlots && slot < 0; ++i) {
        if (cs[i] == s) slot = i;
        else if (cs[i] < 0) cs[slot = i] = s;
      }
      if (slot < 0) {  // a fourth surface in the column: its samples here are left out
        crowded[run].push_back(s);
        for (const std::int32_t o : cs) crowded[run].push_back(o);
        continue;
      }
      const double n = g.Points(v);
      const Eigen::Vector2d from_corner = g.Mean(v).head<2>() - g.size * g.ijk[v].head<2>().cast<double>();
      col_sum[col][slot] += Eigen::Vector3d(from_corner.x() * n, from_corner.y() * n, n).cast<float>();
    }
  });
  for (const auto& run : crowded)
    for (const std::int32_t s : run) out.crowded[s] = 1;
  ColumnIndex col_index;
  col_index.Build(col_xy);
  auto mean_xy = [&](std::int32_t k, int slot) {
    const Eigen::Vector3d m = col_sum[k][slot].cast<double>();
    return Eigen::Vector2d(g.origin.x() + g.size * col_xy[k].x() + m.x() / m.z(),
                           g.origin.y() + g.size * col_xy[k].y() + m.y() / m.z());
  };
  const int r = std::max(1, static_cast<int>(std::ceil(c.neighbour_radius_m / g.size - 1e-9)));
  using Borders = std::map<std::pair<std::int32_t, std::int32_t>, Border>;
  auto visit = [&](std::int32_t k, std::int32_t m, Borders* borders) {
    for (int sa = 0; sa < kSlots; ++sa)
      for (int sb = 0; sb < kSlots; ++sb) {
        const std::int32_t a = col_surf[k][sa], b = col_surf[m][sb];
        if (a < 0 || b < 0 || a >= b) continue;
        // (a in column k, b in column m: the reverse visit has a > b and is skipped.)
        Border& br = (*borders)[{a, b}];
        const Eigen::Vector2d pa = mean_xy(k, sa), pb = mean_xy(m, sb);
        br.mid.push_back(0.5 * (pa + pb));
        br.side_b.push_back(pb);
      }
  };
  // Every unordered pair of columns within r cells, visited both ways, by sweeping each row against
  // the rows up to r above it (sequential in memory: no lookup per neighbour). The rows go in fixed
  // runs, each run's samples found by one thread and the runs joined in their order: each pair's
  // samples in the order of one sweep, for any thread count.
  std::vector<std::int32_t> row_first;
  for (std::size_t k0 = 0; k0 < col_xy.size();) {
    row_first.push_back(static_cast<std::int32_t>(k0));
    std::int32_t rb, re;
    col_index.Row(col_xy[k0].x(), &rb, &re);
    k0 = static_cast<std::size_t>(re);
  }
  constexpr std::int64_t kRowsPerRun = 16;
  const auto runs = static_cast<std::int64_t>((row_first.size() + kRowsPerRun - 1) / kRowsPerRun);
  std::vector<Borders> found(static_cast<std::size_t>(runs));
  ParallelFor(runs, ThreadCount(c.threads), [&](std::int64_t run, int) {
    Borders* borders = &found[static_cast<std::size_t>(run)];
    const auto last = std::min<std::size_t>(static_cast<std::size_t>((run + 1) * kRowsPerRun), row_first.size());
    for (auto row = static_cast<std::size_t>(run * kRowsPerRun); row < last; ++row) {
      const int x = col_xy[row_first[row]].x();
      std::int32_t rb, re;
      col_index.Row(x, &rb, &re);
      for (int dx = 0; dx <= r; ++dx) {
        std::int32_t ob, oe;
        col_index.Row(x + dx, &ob, &oe);
        std::int32_t lo = ob;
        for (std::int32_t k = rb; k < re; ++k) {
          const int y = col_index.y(k);
          while (lo < oe && col_index.y(lo) < y - r) ++lo;
          for (std::int32_t m = lo; m < oe && col_index.y(m) <= y + r; ++m) {
            const int dy = col_index.y(m) - y;
            if (dx * dx + dy * dy > r * r || (dx == 0 && m <= k)) continue;
            const bool mixed = col_surf[k][0] != col_surf[m][0] || col_surf[k][1] >= 0 || col_surf[m][1] >= 0;
            if (!mixed) continue;  // one surface on both sides: no border sample
            visit(k, m, borders);
            visit(m, k, borders);
          }
        }
      }
    }
  });
  for (Borders& run : found)
    for (auto& [ab, br] : run) {
      Border& to = out.borders[ab];
      if (to.mid.empty()) {
        to = std::move(br);
        continue;
      }
      to.mid.insert(to.mid.end(), br.mid.begin(), br.mid.end());
      to.side_b.insert(to.side_b.end(), br.side_b.begin(), br.side_b.end());
    }
  return out;
}

bool RemapBorders(const std::vector<std::int32_t>& remap, EdgeBorders* b) {
  for (std::size_t i = 0; i < remap.size(); ++i)
    if (remap[i] < 0 && i < b->crowded.size() && b->crowded[i]) return false;
  std::map<std::pair<std::int32_t, std::int32_t>, Border> kept;
  for (auto& [ab, br] : b->borders) {
    const std::int32_t a = remap[ab.first], c = remap[ab.second];
    if (a < 0 || c < 0) continue;
    kept[{a, c}] = std::move(br);  // remap keeps the order of the surfaces: a < c still
  }
  b->borders = std::move(kept);
  std::vector<char> crowded;
  for (std::size_t i = 0; i < remap.size(); ++i)
    if (remap[i] >= 0) crowded.push_back(b->crowded[i]);
  b->crowded = std::move(crowded);
  return true;
}

void EdgesFromBorders(const EdgeBorders& sampled, const VoxelGrid& g, const PerceptionConfig& c,
                      const std::vector<std::vector<Eigen::Vector2d>>& members_xy,
                      std::vector<maps::PlanarSurface>* surfaces, std::vector<maps::Edge>* edges,
                      std::vector<maps::SurfacePair>* pairs, std::vector<double>* cut_area_m2, EdgeMemo* memo) {
  // Each boundary also snapped without keeping its voxels, for the area the lines cut it to: kept
  // apart (cut[i]) from the first move refused to it on, the same boundary until then.
  std::vector<std::vector<Eigen::Vector3d>> cut(surfaces->size());
  struct Scratch {
    std::vector<Move> moves, refused;
    std::vector<Eigen::Vector3d> clean;
  };
  // Snaps surface id onto its next line; `first`: its first line, where the boundary has not been
  // cleaned of repeated vertices yet.
  auto snap = [&](maps::SurfaceId id, const SnapLine& line, bool first, Scratch& k) {
    maps::PlanarSurface& s = (*surfaces)[id];
    if (!cut[id].empty()) {
      SnapMoves(cut[id], line, &k.moves);
      if (ApplyMoves(s, k.moves, nullptr, &cut[id], nullptr)) DropRepeated(&cut[id], &k.clean);
    }
    k.refused.clear();
    SnapMoves(s.boundary_W, line, &k.moves);
    const bool moved = ApplyMoves(s, k.moves, &members_xy[id], &s.boundary_W, &k.refused);
    if (cut[id].empty() && !k.refused.empty()) {
      cut[id] = s.boundary_W;
      ApplyMoves(s, k.refused, nullptr, &cut[id], nullptr);
      DropRepeated(&cut[id], &k.clean);
    }
    if (first || moved) DropRepeated(&s.boundary_W, &k.clean);
  };
  const int r = std::max(1, static_cast<int>(std::ceil(c.neighbour_radius_m / g.size - 1e-9)));
  const double near_m = (c.boundary_close_cells + 1.5) * g.size + c.boundary_simplify_m;
  const double line_tol_m = (r + 1) * g.size;
  const double other_reach = 1.5 * g.size + c.boundary_simplify_m;
  // The near-vertical obstacle faces (risers) and their XY bounding boxes, once: a step's edge looks
  // for a riser along it (below), and a long map has many steps and many faces.
  struct Riser {
    std::size_t id;
    Eigen::Vector2d lo, hi;
  };
  std::vector<Riser> risers;
  for (std::size_t i = 0; i < surfaces->size(); ++i) {
    const maps::PlanarSurface& o = (*surfaces)[i];
    if (!IsRiser(o)) continue;
    Riser rs{i, o.boundary_W.front().head<2>(), o.boundary_W.front().head<2>()};
    for (const auto& q : o.boundary_W) {
      rs.lo = rs.lo.cwiseMin(q.head<2>());
      rs.hi = rs.hi.cwiseMax(q.head<2>());
    }
    risers.push_back(rs);
  }
  // The edges of one pair of surfaces, from its border samples and the two planes (the boundaries
  // are not read: the pairs' edges are independent of each other and of the snapping).
  auto pair_edges = [&](const std::pair<std::int32_t, std::int32_t>& ab, const Border& br) {
    std::vector<PairEdge> out;
    if (static_cast<int>(br.mid.size()) < c.min_edge_support) return out;
    const maps::SurfaceId a = ab.first, b = ab.second;  // not a structured binding: clang 14 cannot capture one
    const maps::PlanarSurface& sa = (*surfaces)[a];
    const maps::PlanarSurface& sb = (*surfaces)[b];
    auto gap_at = [&](const Eigen::Vector2d& m) { return std::abs(sa.HeightAt(m.x(), m.y()) - sb.HeightAt(m.x(), m.y())); };
    // The planes' intersection line (where they are not near-parallel): direction n_a × n_b, the
    // point of it nearest the border's centre.
    Eigen::Vector2d lp, lu;
    Eigen::Vector2d bc = Eigen::Vector2d::Zero();  // the border's centre
    for (const auto& m : br.mid) bc += m;
    bc /= static_cast<double>(br.mid.size());
    const bool have_line = IntersectionXY(sa, sb, Eigen::Vector3d(bc.x(), bc.y(), sa.HeightAt(bc.x(), bc.y())),
                                          std::sin(0.5 * c.merge_angle_rad), &lp, &lu);
    // Samples where the surfaces meet (on the line, no height jump) and where they step.
    Border meet, step;
    for (std::size_t i = 0; i < br.mid.size(); ++i) {
      const Eigen::Vector2d q = br.mid[i] - lp;
      const bool on_line = have_line && std::abs(lu.x() * q.y() - lu.y() * q.x()) <= line_tol_m;
      Border& to = on_line ? meet : step;
      to.mid.push_back(br.mid[i]);
      to.side_b.push_back(br.side_b[i]);
    }
    auto emit = [&](const Border& part, bool meets) {
      if (static_cast<int>(part.mid.size()) < c.min_edge_support) return;
      Eigen::Vector2d p = lp, u = lu;
      if (!meets) {  // the line through the border samples
        Eigen::Vector2d mc = Eigen::Vector2d::Zero();
        for (const auto& m : part.mid) mc += m;
        mc /= static_cast<double>(part.mid.size());
        Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
        for (const auto& m : part.mid) S += (m - mc) * (m - mc).transpose();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
        p = mc;
        u = es.eigenvectors().col(1).normalized();
        // Where a riser was found as an obstacle surface along the border, the step's edge is the
        // top of the riser: the upper surface's plane cut by the riser's — exact where the border
        // samples are biased by occlusion at the foot of the riser.
        int upper_a = 0;
        for (const auto& m : part.mid) upper_a += sa.HeightAt(m.x(), m.y()) > sb.HeightAt(m.x(), m.y()) ? 1 : -1;
        const maps::PlanarSurface& up = upper_a >= 0 ? sa : sb;
        double best = (r + 1) * g.size;
        for (const Riser& rs : risers) {
          if ((mc.array() < rs.lo.array() - 1.0).any() || (mc.array() > rs.hi.array() + 1.0).any()) continue;
          const maps::PlanarSurface& o = (*surfaces)[rs.id];
          std::vector<double> dist;
          for (const auto& m : part.mid)
            dist.push_back(std::abs(o.n_W.dot(Eigen::Vector3d(m.x(), m.y(), up.HeightAt(m.x(), m.y()))) + o.offset_m));
          const double med = Median(dist);
          if (med >= best) continue;
          Eigen::Vector2d rp, ru;
          if (!IntersectionXY(up, o, Eigen::Vector3d(mc.x(), mc.y(), up.HeightAt(mc.x(), mc.y())), 1e-6, &rp, &ru))
            continue;
          best = med;
          p = rp;
          u = ru;
        }
      }
      std::vector<double> ts;
      for (const auto& m : part.mid) ts.push_back((m - p).dot(u));
      std::sort(ts.begin(), ts.end());
      const double t0 = ts.front(), t1 = ts.back();
      if (!(t1 - t0 >= std::max(g.size, c.min_edge_length_m))) return;
      const Eigen::Vector2d ea = p + t0 * u, eb = p + t1 * u;
      maps::Edge e;
      e.surface1 = a;
      e.surface2 = b;
      e.dihedral_rad = std::acos(std::clamp(sa.n_W.dot(sb.n_W), -1.0, 1.0));
      if (meets) {
        e.a_W = {ea.x(), ea.y(), sa.HeightAt(ea.x(), ea.y())};
        e.b_W = {eb.x(), eb.y(), sa.HeightAt(eb.x(), eb.y())};
        // Convex when surface b lies below a's plane extended over it.
        Eigen::Vector2d cb = Eigen::Vector2d::Zero();
        for (const auto& q : part.side_b) cb += q;
        cb /= static_cast<double>(part.side_b.size());
        e.shape = sa.HeightAt(cb.x(), cb.y()) > sb.HeightAt(cb.x(), cb.y()) ? maps::EdgeShape::kConvex
                                                                             : maps::EdgeShape::kConcave;
      } else {
        auto top = [&](const Eigen::Vector2d& q) { return std::max(sa.HeightAt(q.x(), q.y()), sb.HeightAt(q.x(), q.y())); };
        std::vector<double> gaps;
        for (const auto& m : part.mid) gaps.push_back(gap_at(m));
        e.a_W = {ea.x(), ea.y(), top(ea)};
        e.b_W = {eb.x(), eb.y(), top(eb)};
        e.shape = maps::EdgeShape::kStep;
        e.step_height_m = Median(gaps);
      }
      // Which side of the line b lies on: where most of its border columns are.
      int b_left = 0;
      for (const auto& q : part.side_b) b_left += u.x() * (q.y() - p.y()) - u.y() * (q.x() - p.x()) > 0.0 ? 1 : -1;
      const double side_b = b_left >= 0 ? 1.0 : -1.0;
      out.push_back({e, meets, {p, u, t0, t1, near_m, other_reach, -side_b}, {p, u, t0, t1, near_m, other_reach, side_b}});
    };
    emit(meet, true);
    emit(step, false);
    return out;
  };
  // The pairs' edges on threads, then, in the pairs' order, the edges, the pairs and each surface's
  // lines in the order it meets them; each surface snapped onto its lines in that order on threads
  // (a snap moves one surface's boundary only): the same maps for any thread count.
  std::vector<decltype(sampled.borders)::const_iterator> border;
  for (auto it = sampled.borders.begin(); it != sampled.borders.end(); ++it) border.push_back(it);
  // A pair found before with the same samples has the same edges; the others are computed.
  const bool reuse = memo != nullptr && memo->valid && memo->lines.size() == surfaces->size();
  std::vector<std::vector<PairEdge>> found(border.size());
  std::vector<std::int64_t> todo;
  for (std::size_t k = 0, j = 0; k < border.size(); ++k) {
    if (reuse) {
      while (j < memo->pair.size() && memo->pair[j] < border[k]->first) ++j;
      const Border& br = border[k]->second;
      if (j < memo->pair.size() && memo->pair[j] == border[k]->first && memo->samples[j].mid == br.mid &&
          memo->samples[j].side_b == br.side_b) {
        found[k] = std::move(memo->found[j]);
        continue;
      }
    }
    todo.push_back(static_cast<std::int64_t>(k));
  }
  ParallelFor(static_cast<std::int64_t>(todo.size()), ThreadCount(c.threads), [&](std::int64_t i, int) {
    const auto k = static_cast<std::size_t>(todo[i]);
    found[k] = pair_edges(border[k]->first, border[k]->second);
  });
  std::vector<std::vector<SnapLine>> lines(surfaces->size());
  for (const auto& pair : found)
    for (const PairEdge& pe : pair) {
      lines[pe.edge.surface1].push_back(pe.line_a);
      lines[pe.edge.surface2].push_back(pe.line_b);
      if (pe.meets) pairs->push_back({pe.edge.surface1, pe.edge.surface2, static_cast<maps::EdgeId>(edges->size())});
      edges->push_back(pe.edge);
    }
  // Each surface's snapping, areas and copy for the memo in one item: the thread that wrote its
  // boundary reads it.
  std::vector<Scratch> scratch(static_cast<std::size_t>(ThreadCount(c.threads)));
  std::vector<std::vector<Eigen::Vector3d>> memo_boundary(memo ? surfaces->size() : 0);
  cut_area_m2->resize(cut.size());
  ParallelFor(static_cast<std::int64_t>(surfaces->size()), ThreadCount(c.threads), [&](std::int64_t i, int worker) {
    maps::PlanarSurface& s = (*surfaces)[i];
    if (reuse && SameLines(memo->lines[i], lines[i])) {  // the same boundary, the same lines
      s.boundary_W = std::move(memo->boundary_W[i]);
      cut[i] = std::move(memo->cut[i]);
    } else {
      for (std::size_t k = 0; k < lines[i].size(); ++k)
        snap(static_cast<maps::SurfaceId>(i), lines[i][k], k == 0, scratch[worker]);
    }
    s.area_m2 = PolygonArea3D(s.boundary_W);
    (*cut_area_m2)[i] = cut[i].empty() ? s.area_m2 : PolygonArea3D(cut[i]);
    if (memo) memo_boundary[i] = s.boundary_W;
  });
  if (memo == nullptr) return;
  memo->valid = true;
  memo->pair.clear();
  memo->samples.clear();
  for (const auto& it : border) {
    memo->pair.push_back(it->first);
    memo->samples.push_back(it->second);
  }
  memo->found = std::move(found);
  memo->lines = std::move(lines);
  memo->boundary_W = std::move(memo_boundary);
  memo->cut = std::move(cut);
}

void RemapEdgeMemo(const std::vector<std::int32_t>& remap, const std::vector<maps::PlanarSurface>& before,
                   EdgeMemo* memo) {
  if (!memo->valid) return;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < remap.size(); ++i) {
    if (remap[i] >= 0) {
      ++kept;
      continue;
    }
    // A step's edge looks for risers along it: a dropped one would change the edges near it.
    if (IsRiser(before[i])) {
      memo->valid = false;
      return;
    }
  }
  EdgeMemo out;
  out.valid = true;
  for (std::size_t k = 0; k < memo->pair.size(); ++k) {
    const std::int32_t a = remap[memo->pair[k].first], b = remap[memo->pair[k].second];
    if (a < 0 || b < 0) continue;
    out.pair.emplace_back(a, b);  // remap keeps the order of the surfaces: a < b still
    out.samples.push_back(std::move(memo->samples[k]));
    for (PairEdge& pe : memo->found[k]) {
      pe.edge.surface1 = a;
      pe.edge.surface2 = b;
    }
    out.found.push_back(std::move(memo->found[k]));
  }
  out.lines.resize(kept);
  out.boundary_W.resize(kept);
  out.cut.resize(kept);
  for (std::size_t i = 0; i < remap.size(); ++i) {
    if (remap[i] < 0) continue;
    out.lines[remap[i]] = std::move(memo->lines[i]);
    out.boundary_W[remap[i]] = std::move(memo->boundary_W[i]);
    out.cut[remap[i]] = std::move(memo->cut[i]);
  }
  *memo = std::move(out);
}

}  // namespace slipnav::perception::internal
