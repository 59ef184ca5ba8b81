// Normals, region growing, refits and merging.

#include "regions.h"

#include "radix_sort.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <numeric>

namespace slipnav::perception::internal {
namespace {

// The bits of a curvature (≥ 0, finite) as an unsigned key: for non-negative floats the bit
// patterns order as the values do, and equal values have equal bits (−0 is not a curvature).
std::uint32_t CurvatureKey(float curvature) {
  std::uint32_t bits;
  std::memcpy(&bits, &curvature, sizeof bits);
  return bits;
}

// Each region's voxels, in voxel order: voxels[first[k] .. first[k + 1]) (a counting sort by
// label). A thread that takes a region then sums over them in the order one thread would.
struct RegionMembers {
  std::vector<std::int32_t> first;
  BigVector<std::int32_t> voxels;
  std::int32_t Begin(std::size_t k) const { return first[k]; }
  std::int32_t End(std::size_t k) const { return first[k + 1]; }
};
// The size from which BigVector takes its blocks from the kernel (big_vector.h).
constexpr std::size_t kLargeBlockBytes = HugePageAllocator<char>::kThreshold;

RegionMembers MembersOf(const Regions& r, std::size_t nr) {
  RegionMembers m;
  m.first.assign(nr + 1, 0);
  for (const std::int32_t l : r.label)
    if (l >= 0) ++m.first[static_cast<std::size_t>(l) + 1];
  for (std::size_t k = 0; k < nr; ++k) m.first[k + 1] += m.first[k];
  m.voxels.resize(static_cast<std::size_t>(m.first[nr]));
  std::vector<std::int32_t> next(m.first.begin(), m.first.end() - 1);
  for (std::size_t v = 0; v < r.label.size(); ++v)
    if (r.label[v] >= 0) m.voxels[static_cast<std::size_t>(next[r.label[v]]++)] = static_cast<std::int32_t>(v);
  return m;
}

// Calls fn(k) for the regions k in [0, nr) on `threads` threads (0: one per core), in runs of 32
// consecutive regions: a thread's results are then neighbours in memory, not interleaved with the
// other threads' in one cache line (which made the refits slower on two threads than on one).
template <class Fn>
void ForEachRegion(std::size_t nr, int threads, Fn&& fn) {
  constexpr std::size_t kRun = 32;
  const std::size_t runs = (nr + kRun - 1) / kRun;
  ParallelFor(static_cast<std::int64_t>(runs), runs < 2 ? 1 : ThreadCount(threads), [&](std::int64_t run, int) {
    const std::size_t end = std::min(nr, static_cast<std::size_t>(run + 1) * kRun);
    for (auto k = static_cast<std::size_t>(run) * kRun; k < end; ++k) fn(k);
  });
}

}  // namespace

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.dot(b)), 0.0, 1.0));  // unsigned: normals of either sign
}

Moments NeighbourhoodMoments(const VoxelGrid& g, std::int32_t v) {
  // Summed about v's centre, each neighbour's moments moved by its centre's offset d from v's (a
  // few voxels): Σq + n d and Σqqᵀ + d Σqᵀ + Σq dᵀ + n d dᵀ; then moved to grid coordinates once.
  const VoxelMoments& own = g.voxel_moments[v];
  double n = own.n, s[3] = {own.s[0], own.s[1], own.s[2]};
  double ss[6] = {own.ss[0], own.ss[1], own.ss[2], own.ss[3], own.ss[4], own.ss[5]};
  const Eigen::Vector3i& o = g.ijk[v];
  for (int k = g.nb_start[v]; k < g.nb_start[v + 1]; ++k) {
    const std::int32_t u = g.nb[k];
    const VoxelMoments& m = g.voxel_moments[u];
    const double nu = m.n, qx = m.s[0], qy = m.s[1], qz = m.s[2];
    const double dx = (g.ijk[u].x() - o.x()) * g.size, dy = (g.ijk[u].y() - o.y()) * g.size,
                 dz = (g.ijk[u].z() - o.z()) * g.size;
    n += nu;
    s[0] += qx + nu * dx;
    s[1] += qy + nu * dy;
    s[2] += qz + nu * dz;
    ss[0] += m.ss[0] + dx * (2.0 * qx + nu * dx);
    ss[1] += m.ss[1] + dx * qy + qx * dy + nu * dx * dy;
    ss[2] += m.ss[2] + dx * qz + qx * dz + nu * dx * dz;
    ss[3] += m.ss[3] + dy * (2.0 * qy + nu * dy);
    ss[4] += m.ss[4] + dy * qz + qy * dz + nu * dy * dz;
    ss[5] += m.ss[5] + dz * (2.0 * qz + nu * dz);
  }
  Moments out;
  out.n = n;
  out.s = Eigen::Vector3d(s[0], s[1], s[2]);
  for (int i = 0; i < 6; ++i) out.ss[i] = ss[i];
  out.Translate(g.Centre(static_cast<std::size_t>(v)));
  return out;
}

std::size_t MarkOutliers(const VoxelGrid& g, const PerceptionConfig& c, Regions* r) {
  const std::size_t n = g.Size();
  r->outlier.assign(n, 0);
  std::size_t outliers = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r->outlier[i] = IsOutlierVoxel(g.nb_start[i + 1] - g.nb_start[i], g.Points(i), c.outlier_min_neighbours,
                                   c.min_points_per_voxel);
    outliers += r->outlier[i];
  }
  return outliers;
}

void ComputeNormals(const VoxelGrid& g, const PerceptionConfig& c, Regions* r, const std::vector<char>* only) {
  const std::size_t n = g.Size();
  if (!only) r->voxel_fit.assign(n, VoxelNormal{});
  ForEachVoxel(n, c.threads, [&](std::int32_t v) {
    if (only && !(*only)[v]) {
      if (r->outlier[v]) r->voxel_fit[v] = VoxelNormal{};
      return;
    }
    r->voxel_fit[v] = r->outlier[v] ? VoxelNormal{} : NormalOf(FitPlane(NeighbourhoodMoments(g, v)));
  });
}

void GrowRegions(const VoxelGrid& g, const PerceptionConfig& c, Regions* r) {
  const std::size_t n = g.Size();
  // While growing, a voxel that can never join a region (an outlier, or no normal) is labelled −2:
  // one read of a neighbour's label then tells whether it is open, where three scattered reads
  // (label, outlier, normal) made the growing's cache misses.
  constexpr std::int32_t kClosed = -2;
  r->label.resize(n);
  ForEachVoxel(n, c.threads, [&](std::int32_t v) { r->label[v] = r->outlier[v] || !r->voxel_fit[v].valid() ? kClosed : -1; });
  r->plane.clear();
  r->moments.clear();
  // Seeds, flattest first, ties by voxel index: the seed voxels in voxel order, radix-sorted (stable)
  // on their curvature's bits (linear; a comparison sort was growing's one n log n step), 4 B each.
  BigVector<std::int32_t> seeds;
  for (std::size_t v = 0; v < n; ++v)
    if (r->label[v] != kClosed && r->voxel_fit[v].Curvature() < c.seed_max_curvature)
      seeds.push_back(static_cast<std::int32_t>(v));
  RadixSort(&seeds, 0, 32, [&](std::int32_t v) { return std::uint64_t{CurvatureKey(r->voxel_fit[v].curvature)}; });
  const double cos_angle = std::cos(c.grow_angle_rad);
  std::deque<std::int32_t> queue;
  for (const std::int32_t seed : seeds) {
    if (r->label[seed] >= 0) continue;
    const auto id = static_cast<std::int32_t>(r->plane.size());
    PlaneFit plane = FitPlane(NeighbourhoodMoments(g, seed));
    Moments acc = g.MomentsOf(seed);
    double next_refit = 8.0;
    std::size_t members = 1;
    r->label[seed] = id;
    queue.assign(1, seed);
    while (!queue.empty()) {
      const std::int32_t v = queue.front();
      queue.pop_front();
      for (int k = g.nb_start[v]; k < g.nb_start[v + 1]; ++k) {
        const std::int32_t u = g.nb[k];
        if (r->label[u] != -1) continue;  // in a region, or closed
        if (std::abs(r->voxel_fit[u].n.cast<double>().dot(plane.n)) < cos_angle) continue;
        if (std::abs(plane.n.dot(g.Mean(u)) + plane.d) > c.grow_distance_m) continue;
        r->label[u] = id;
        acc.Add(g.MomentsOf(u));
        ++members;
        if (r->voxel_fit[u].Curvature() < c.grow_max_curvature) queue.push_back(u);
        if (static_cast<double>(members) >= next_refit) {
          const PlaneFit f = FitPlane(acc);
          if (f.valid) plane = f;
          next_refit *= 1.5;
        }
      }
    }
    r->plane.push_back(plane);
    r->moments.push_back(acc);
  }
  ForEachVoxel(n, c.threads, [&](std::int32_t v) { r->label[v] = std::max(r->label[v], std::int32_t{-1}); });
  RefitRegions(g, r, c.threads);
}

void RefitRegions(const VoxelGrid& g, Regions* r, int threads) {
  const std::size_t nr = r->plane.size();
  r->moments.assign(nr, Moments{});
  for (std::size_t v = 0; v < g.Size(); ++v)
    if (r->label[v] >= 0) r->moments[r->label[v]].Add(g.MomentsOf(v));
  // The fits, a few thousand eigensolves, on threads.
  ForEachRegion(nr, threads, [&](std::size_t k) { r->plane[k] = FitPlane(r->moments[k]); });
}

void RefineRegions(const VoxelGrid& g, const PerceptionConfig& c, Regions* r) {
  const double max_ms = c.assign_rms_m * c.assign_rms_m;
  // Planes that fit a voxel about equally well (within this much mean squared distance) are a tie,
  // broken by the labels of its neighbours: where three planes pass through one crest line, the
  // voxels on it go to the surfaces around them, not to a plane that merely passes through.
  const double tie_ms = 0.16 * max_ms;
  BigVector<std::int32_t> next(g.Size());
  for (int it = 0; it < c.refine_iterations; ++it) {
    // Each voxel's new label from the old labels alone (a Jacobi sweep): the voxels on threads.
    ForEachVoxelBlock(g.Size(), c.threads, [&](std::int32_t begin, std::int32_t end) {
      std::vector<std::pair<std::int32_t, double>> cand;
      for (std::int32_t v = begin; v < end; ++v) {
        next[v] = r->label[v];
        if (r->outlier[v]) continue;
        cand.clear();
        std::int32_t last = -1;  // neighbours come in runs of one label
        auto consider = [&](std::int32_t l) {
          if (l < 0 || l == last || !r->plane[l].valid) return;
          last = l;
          for (auto& [cl, ms] : cand)
            if (cl == l) return;
          const double ms = g.MeanSquaredDistance(r->plane[l], v);
          if (ms < max_ms) cand.emplace_back(l, ms);
        };
        consider(r->label[v]);
        for (int k = g.nb_start[v]; k < g.nb_start[v + 1]; ++k) consider(r->label[g.nb[k]]);
        if (cand.size() < 2) {  // no plane, or one: no tie to break
          next[v] = cand.empty() ? -1 : cand.front().first;
          continue;
        }
        double best_ms = cand.front().second;
        for (const auto& [l, ms] : cand) best_ms = std::min(best_ms, ms);
        std::int32_t best = -1;
        int best_votes = -1;
        double best_tie_ms = 0.0;
        for (const auto& [l, ms] : cand) {
          if (ms > best_ms + tie_ms) continue;
          int votes = 0;
          for (int k = g.nb_start[v]; k < g.nb_start[v + 1]; ++k) votes += r->label[g.nb[k]] == l;
          if (votes > best_votes || (votes == best_votes && (ms < best_tie_ms || (ms == best_tie_ms && l < best)))) {
            best = l;
            best_votes = votes;
            best_tie_ms = ms;
          }
        }
        next[v] = best;
      }
    });
    r->label.swap(next);
    RefitRegions(g, r, c.threads);
  }
}

namespace {

// Which regions dissolve (AbsorbRegions()): those with at least 80 % of their points (`points`,
// per region) on the plane of a larger region they touch.
std::vector<char> DissolvingRegions(const VoxelGrid& g, const PerceptionConfig& c, const Regions& r,
                                    const RegionMembers& members, const std::vector<double>& points) {
  const std::size_t nr = r.plane.size();
  const double max_ms = c.assign_rms_m * c.assign_rms_m;
  const double most = nr > 0 ? *std::max_element(points.begin(), points.end()) : 0.0;
  // Whether a region dissolves depends on the larger regions it touches only, and none of them has
  // dissolved before it (smallest first): so each region decides alone, on threads. A large
  // region's voxels are taken in chunks (a plane that is not the largest would otherwise keep one
  // thread busy while the other waits): which larger regions it touches, and how many of its
  // points (whole counts, summed exactly) fit their planes, do not depend on the order they are
  // taken in.
  constexpr std::int32_t kChunk = 2048;
  struct Chunk {
    std::size_t k;
    std::int32_t begin, end;
  };
  std::vector<Chunk> chunks;
  std::vector<std::size_t> first_chunk(nr + 1, 0);
  for (std::size_t k = 0; k < nr; ++k) {
    first_chunk[k] = chunks.size();
    if (!(points[k] > 0.0) || points[k] == most) continue;  // nothing larger to go to
    for (std::int32_t b = members.Begin(k); b < members.End(k); b += kChunk)
      chunks.push_back({k, b, std::min(b + kChunk, members.End(k))});
  }
  first_chunk[nr] = chunks.size();
  // The larger regions each chunk's voxels touch, then each region's from its chunks'.
  std::vector<std::vector<std::int32_t>> touched(chunks.size());
  ForEachRegion(chunks.size(), c.threads, [&](std::size_t i) {
    const Chunk& ch = chunks[i];
    std::vector<std::int32_t>& others = touched[i];
    for (std::int32_t j = ch.begin; j < ch.end; ++j) {
      const std::int32_t v = members.voxels[j];
      for (int q = g.nb_start[v]; q < g.nb_start[v + 1]; ++q) {
        const std::int32_t l = r.label[g.nb[q]];
        if (l >= 0 && points[l] > points[ch.k] && r.plane[l].valid &&
            std::find(others.begin(), others.end(), l) == others.end())
          others.push_back(l);
      }
    }
  });
  for (std::size_t k = 0; k < nr; ++k) {
    if (first_chunk[k + 1] - first_chunk[k] < 2) continue;
    std::vector<std::int32_t>& others = touched[first_chunk[k]];
    for (std::size_t i = first_chunk[k] + 1; i < first_chunk[k + 1]; ++i)
      for (const std::int32_t l : touched[i])
        if (std::find(others.begin(), others.end(), l) == others.end()) others.push_back(l);
  }
  // The points of each chunk that fit one of those planes.
  std::vector<double> fit(chunks.size(), 0.0);
  ForEachRegion(chunks.size(), c.threads, [&](std::size_t i) {
    const Chunk& ch = chunks[i];
    const std::vector<std::int32_t>& others = touched[first_chunk[ch.k]];
    for (std::int32_t j = ch.begin; j < ch.end; ++j) {
      const std::int32_t v = members.voxels[j];
      bool ok = false;
      for (const std::int32_t l : others) ok = ok || g.MeanSquaredDistance(r.plane[l], v) < max_ms;
      if (ok) fit[i] += g.Points(v);
    }
  });
  std::vector<char> dissolved(nr, 0);
  for (std::size_t k = 0; k < nr; ++k) {
    if (first_chunk[k + 1] == first_chunk[k] || touched[first_chunk[k]].empty()) continue;
    double region_fit = 0.0;
    for (std::size_t i = first_chunk[k]; i < first_chunk[k + 1]; ++i) region_fit += fit[i];
    dissolved[k] = region_fit >= 0.8 * points[k];
  }
  return dissolved;
}

}  // namespace

void AbsorbRegions(const VoxelGrid& g, const PerceptionConfig& c, Regions* r) {
  const std::size_t nr = r->plane.size();
  const RegionMembers members = MembersOf(*r, nr);
  std::vector<double> points(nr, 0.0);
  for (std::size_t v = 0; v < g.Size(); ++v)
    if (r->label[v] >= 0) points[r->label[v]] += g.Points(v);
  const std::vector<char> dissolved = DissolvingRegions(g, c, *r, members, points);
  for (std::size_t k = 0; k < nr; ++k)
    if (dissolved[k])
      for (std::int32_t j = members.Begin(k); j < members.End(k); ++j) r->label[members.voxels[j]] = -1;
  // The dissolved voxels go to the best-fitting plane near them.
  PerceptionConfig once = c;
  once.refine_iterations = std::max(1, c.refine_iterations);
  RefineRegions(g, once, r);
}

void RefitCores(const VoxelGrid& g, const PerceptionConfig& c, Regions* r, const std::function<void()>& beside) {
  const std::size_t nr = r->plane.size();
  const RegionMembers members = MembersOf(*r, nr);
  const double max_ms = c.assign_rms_m * c.assign_rms_m;
  std::vector<PlaneFit> refit(nr);  // the planes are read across regions: replaced once all are fitted
  // Item 0 is the work beside, taken first; the thread that takes it joins the regions after.
  const std::int64_t first = beside ? 1 : 0;
  const std::int64_t items = static_cast<std::int64_t>(nr) + first;
  ParallelFor(items, items < 2 ? 1 : ThreadCount(c.threads), [&](std::int64_t item, int) {
    if (item < first) {
      beside();
      return;
    }
    const auto k = static_cast<std::size_t>(item - first);
    // The regions this one touches, then its moments with and without the voxels that fit one of
    // their planes too.
    std::vector<std::int32_t> touching;
    for (std::int32_t j = members.Begin(k); j < members.End(k); ++j) {
      const std::int32_t v = members.voxels[j];
      for (int q = g.nb_start[v]; q < g.nb_start[v + 1]; ++q) {
        const std::int32_t b = r->label[g.nb[q]];
        if (b >= 0 && b != static_cast<std::int32_t>(k) && std::find(touching.begin(), touching.end(), b) == touching.end())
          touching.push_back(b);
      }
    }
    Moments core, all;
    for (std::int32_t j = members.Begin(k); j < members.End(k); ++j) {
      const std::int32_t v = members.voxels[j];
      all.Add(g.MomentsOf(v));
      bool ambiguous = false;
      for (const std::int32_t b : touching)
        ambiguous = ambiguous || (r->plane[b].valid && g.MeanSquaredDistance(r->plane[b], v) < max_ms);
      if (!ambiguous) core.Add(g.MomentsOf(v));
    }
    refit[k] = core.n >= 0.5 * all.n ? FitPlane(core) : FitPlane(all);
    r->moments[k] = all;
  });
  for (std::size_t k = 0; k < nr; ++k)
    if (refit[k].valid) r->plane[k] = refit[k];
}

std::vector<RegionTouch> TouchingRegions(const VoxelGrid& g, const Regions& r, int threads, bool on_threads) {
  const std::size_t nr = r.plane.size();
  std::vector<RegionTouch> out;
  if (!on_threads) {
    std::map<std::pair<std::int32_t, std::int32_t>, int> touching;
    for (std::size_t v = 0; v < g.Size(); ++v) {
      const std::int32_t a = r.label[v];
      if (a < 0) continue;
      for (int k = g.nb_start[v]; k < g.nb_start[v + 1]; ++k) {
        const std::int32_t b = r.label[g.nb[k]];
        if (b > a) ++touching[{a, b}];
      }
    }
    out.reserve(touching.size());
    for (const auto& [ab, links] : touching) out.push_back({ab.first, ab.second, links});
    return out;
  }
  // Runs of 256 regions on threads, each region's pairs found over its voxels and sorted by b.
  const RegionMembers members = MembersOf(r, nr);
  constexpr std::size_t kRun = 256;
  std::vector<std::vector<RegionTouch>> runs((nr + kRun - 1) / kRun);
  ParallelFor(static_cast<std::int64_t>(runs.size()), runs.size() < 2 ? 1 : ThreadCount(threads),
              [&](std::int64_t run, int) {
    std::vector<RegionTouch>& t = runs[static_cast<std::size_t>(run)];
    const std::size_t first = static_cast<std::size_t>(run) * kRun, last = std::min(nr, first + kRun);
    for (std::size_t k = first; k < last; ++k) {
      const auto a = static_cast<std::int32_t>(k);
      const auto from = static_cast<std::ptrdiff_t>(t.size());
      for (std::int32_t j = members.Begin(k); j < members.End(k); ++j) {
        const std::int32_t v = members.voxels[j];
        for (int q = g.nb_start[v]; q < g.nb_start[v + 1]; ++q) {
          const std::int32_t b = r.label[g.nb[q]];
          if (b <= a) continue;
          const auto it = std::find_if(t.begin() + from, t.end(), [b](const RegionTouch& e) { return e.b == b; });
          if (it == t.end()) t.push_back({a, b, 1});
          else ++it->links;
        }
      }
      std::sort(t.begin() + from, t.end(), [](const RegionTouch& x, const RegionTouch& y) { return x.b < y.b; });
    }
  });
  for (const auto& run : runs) out.insert(out.end(), run.begin(), run.end());
  return out;
}

void MergeRegions(const VoxelGrid& g, const PerceptionConfig& c, Regions* r) {
  const std::size_t nr = r->plane.size();
  // On threads for a grid whose list of each region's voxels stays under the 4 MB of a large block;
  // a larger cloud's pass over the voxels keeps its peak memory down (freeing a larger block moves
  // glibc's threshold for handing blocks back to the kernel: docs/bad-inputs.md).
  const bool on_threads = g.Size() < kLargeBlockBytes / sizeof(std::int32_t);
  UnionFind uf(nr);
  for (const RegionTouch& t : TouchingRegions(g, *r, c.threads, on_threads)) {
    const PlaneFit &pa = r->plane[t.a], &pb = r->plane[t.b];
    if (!pa.valid || !pb.valid || t.links < 2) continue;
    if (AngleBetween(pa.n, pb.n) > c.merge_angle_rad) continue;
    if (std::abs(pa.n.dot(pb.centroid) + pa.d) > c.merge_distance_m) continue;
    if (std::abs(pb.n.dot(pa.centroid) + pb.d) > c.merge_distance_m) continue;
    uf.Unite(t.a, t.b);
  }
  for (auto& l : r->label)
    if (l >= 0) l = uf.Find(l);
  // Renumber: largest region (most points) first, ties by old id, so ids are deterministic.
  std::vector<double> points(nr, 0.0);
  for (std::size_t v = 0; v < g.Size(); ++v)
    if (r->label[v] >= 0) points[r->label[v]] += g.Points(v);
  std::vector<std::int32_t> order;
  for (std::size_t k = 0; k < nr; ++k)
    if (points[k] > 0) order.push_back(static_cast<std::int32_t>(k));
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return points[a] > points[b]; });
  std::vector<std::int32_t> remap(nr, -1);
  for (std::size_t i = 0; i < order.size(); ++i) remap[order[i]] = static_cast<std::int32_t>(i);
  for (auto& l : r->label)
    if (l >= 0) l = remap[l];
  r->plane.assign(order.size(), PlaneFit{});
  RefitRegions(g, r, c.threads);
}

}  // namespace slipnav::perception::internal

namespace slipnav::perception::internal {

bool ListsHoldTheBlocks(const VoxelGrid& g, const PerceptionConfig& c) {
  return g.nb_start.size() == g.Size() + 1 && NeighbourhoodCells2(c.neighbour_radius_m, g.size) >= 3;
}

// The lists come by dx, then dy, then iz, as ForEachInBlock visits a block, and what they hold
// beyond the block (farther voxels, a ring's neighbours past its gap) is skipped, so the search is
// the same either way; the lists are a scan instead of a lookup per row of the block.
void UnlabelledComponent(const VoxelGrid& g, const Regions& r, std::int32_t v0, bool in_lists, BigVector<char>* seen,
                         std::vector<std::int32_t>* comp, std::vector<std::int32_t>* queue) {
  comp->clear();
  queue->assign(1, v0);
  (*seen)[v0] = 1;
  const auto visit = [&](std::int32_t u) {
    if ((*seen)[u] || r.label[u] >= 0 || r.outlier[u]) return;
    (*seen)[u] = 1;
    queue->push_back(u);
  };
  while (!queue->empty()) {
    const std::int32_t v = queue->back();
    queue->pop_back();
    comp->push_back(v);
    const Eigen::Vector3i& k = g.ijk[v];
    if (!in_lists) {
      g.ForEachInBlock(k.x(), k.y(), k.z(), visit);
      continue;
    }
    for (std::int32_t i = g.nb_start[v]; i < g.nb_start[v + 1]; ++i) {
      const std::int32_t u = g.nb[i];
      if (((g.ijk[u] - k).cwiseAbs().array() <= 1).all()) visit(u);
    }
  }
}

ThinObstacles FindThinObstacleSets(const VoxelGrid& g, const PerceptionConfig& c, const Regions& r,
                                   UnlabelledSets* left_whole) {
  const std::size_t n = g.Size();
  const double cos_obstacle = std::cos(c.obstacle_slope_rad);
  const double max_ms = c.assign_rms_m * c.assign_rms_m;
  BigVector<char> seen(n, 0);
  std::vector<std::int32_t> comp, kept, queue;
  ThinObstacles faces;
  if (left_whole) *left_whole = UnlabelledSets{{}, {0}};
  const auto keep_whole = [&] {  // the set is left as it is
    if (!left_whole) return;
    left_whole->voxels.insert(left_whole->voxels.end(), comp.begin(), comp.end());
    left_whole->start.push_back(left_whole->voxels.size());
  };
  const bool in_lists = ListsHoldTheBlocks(g, c);
  // A face's voxels are all in its set, and every voxel of a set is seen once it is searched: the
  // sets found do not depend on the faces' labels, which are given afterwards.
  for (std::size_t v0 = 0; v0 < n; ++v0) {
    if (r.label[v0] >= 0 || r.outlier[v0] || seen[v0]) continue;
    UnlabelledComponent(g, r, static_cast<std::int32_t>(v0), in_lists, &seen, &comp, &queue);
    if (c.thin_obstacle_min_voxels == 0 || comp.size() < static_cast<std::size_t>(c.thin_obstacle_min_voxels)) {
      keep_whole();
      continue;
    }
    // A plane through it, refitted without the voxels off it (the corners where the face meets
    // the ground hold points of both).
    kept = comp;
    PlaneFit f;
    Moments m;
    for (int it = 0; it < 4; ++it) {
      m = Moments{};
      for (const std::int32_t v : kept) m.Add(g.MomentsOf(v));
      f = FitPlane(m);
      if (!f.valid) break;
      std::vector<std::int32_t> next;
      for (const std::int32_t v : comp)
        if (g.MeanSquaredDistance(f, v) <= max_ms) next.push_back(v);
      if (next.size() == kept.size() || next.size() < 3) break;
      kept.swap(next);
    }
    if (!f.valid || kept.size() < static_cast<std::size_t>(c.thin_obstacle_min_voxels) || f.n.z() >= cos_obstacle ||
        f.MeanSquaredDistance(m) > max_ms) {
      keep_whole();
      continue;
    }
    faces.voxels.insert(faces.voxels.end(), kept.begin(), kept.end());
    faces.start.push_back(faces.voxels.size());
    faces.plane.push_back(f);
    faces.moments.push_back(m);
  }
  return faces;
}

void AddThinObstacles(const ThinObstacles& faces, Regions* r) {
  for (std::size_t k = 0; k < faces.plane.size(); ++k) {
    const auto label = static_cast<std::int32_t>(r->plane.size());
    for (std::size_t j = faces.start[k]; j < faces.start[k + 1]; ++j) r->label[faces.voxels[j]] = label;
    r->plane.push_back(faces.plane[k]);
    r->moments.push_back(faces.moments[k]);
  }
}

void FindRoughGround(const VoxelGrid& g, const PerceptionConfig& c, Regions* r, const UnlabelledSets* whole) {
  if (!(c.rough_max_rms_m > 0.0)) return;
  const double cos_obstacle = std::cos(c.obstacle_slope_rad);
  const double max_ms = c.rough_max_rms_m * c.rough_max_rms_m;
  BigVector<char> seen(g.Size(), 0);
  std::vector<std::int32_t> comp, queue;
  // A set left whole is found again from its least voxel, by the same search over the same
  // unlabelled voxels (none of its neighbours was labelled since: they are all in it), so it is
  // taken as it is.
  std::size_t next_whole = 0;
  const std::size_t wholes = whole ? whole->start.size() - 1 : 0;
  const bool in_lists = ListsHoldTheBlocks(g, c);
  for (std::size_t v0 = 0; v0 < g.Size(); ++v0) {
    if (r->label[v0] >= 0 || r->outlier[v0] || seen[v0]) continue;
    while (next_whole < wholes && static_cast<std::size_t>(whole->voxels[whole->start[next_whole]]) < v0) ++next_whole;
    if (next_whole < wholes && static_cast<std::size_t>(whole->voxels[whole->start[next_whole]]) == v0) {
      comp.assign(whole->voxels.begin() + static_cast<std::ptrdiff_t>(whole->start[next_whole]),
                  whole->voxels.begin() + static_cast<std::ptrdiff_t>(whole->start[next_whole + 1]));
      for (const std::int32_t v : comp) seen[v] = 1;
    } else {
      UnlabelledComponent(g, *r, static_cast<std::int32_t>(v0), in_lists, &seen, &comp, &queue);
    }
    if (comp.size() < static_cast<std::size_t>(c.rough_min_voxels)) continue;
    Moments m;
    for (const std::int32_t v : comp) m.Add(g.MomentsOf(v));
    const PlaneFit f = FitPlane(m);
    if (!f.valid || f.n.z() < cos_obstacle || f.MeanSquaredDistance(m) > max_ms) continue;
    const std::int32_t label = static_cast<std::int32_t>(r->plane.size());
    for (const std::int32_t v : comp) r->label[v] = label;
    r->plane.push_back(f);
    r->moments.push_back(m);
  }
}

}  // namespace slipnav::perception::internal

namespace slipnav::perception::internal {

void SnapVerticalObstacles(const PerceptionConfig& c, Regions* r) {
  const double sin_snap = std::sin(c.vertical_snap_rad);
  for (PlaneFit& f : r->plane) {
    if (!f.valid || !(std::abs(f.n.z()) < sin_snap)) continue;
    const Eigen::Vector3d nh = Eigen::Vector3d(f.n.x(), f.n.y(), 0.0).normalized();
    f.n = nh;
    f.d = -nh.dot(f.centroid);
  }
}

}  // namespace slipnav::perception::internal
