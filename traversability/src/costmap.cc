// Slip costmaps.

#include "slipnav/traversability/costmap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "slipnav/common/parallel.h"

namespace slipnav::traversability {

double Costmap::YawRad(int k) const { return 2.0 * slip::kPi * k / headings; }

CostmapGrid CostmapGridFor(const maps::TerrainMap& map, double resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    throw std::invalid_argument("costmap: resolution must be > 0");
  CostmapGrid g;
  g.origin_xy = map.min_xy();
  g.resolution_m = resolution_m;
  const Eigen::Vector2d ext = map.max_xy() - map.min_xy();
  const double w = std::ceil(ext.x() / resolution_m), h = std::ceil(ext.y() / resolution_m);
  if (w * h > 5e7) throw std::invalid_argument("costmap: more than 50 M cells: coarser resolution");
  g.width = std::max(1, static_cast<int>(w));
  g.height = std::max(1, static_cast<int>(h));
  return g;
}

Costmap ComputeCostmap(const PoseEvaluator& ev, const CostmapOptions& o) {
  const CostmapGrid g = CostmapGridFor(ev.map(), o.resolution_m);
  return ComputeCostmapWindow(ev, o.headings, g, {0, 0, g.height, g.width}, o.threads);
}

namespace {

using Verdicts = std::array<std::int64_t, static_cast<size_t>(Rejection::kCount)>;

// With the contact-set margin, each state's solve starts from the same heading of the cell to its
// left (5 cm away at 5 cm cells: the polish alone solves most of them), in chains of kChainCells
// cells that start at the grid's columns 0, kChainCells, 2·kChainCells, … from the first heading
// solved cold and each further one from the one before (or cold: after a cell off the map). A cell's
// chain is thus the same in any window and on any thread, and so is its value: a window that starts
// inside a chain evaluates the chain's cells to its left first, without reporting them.
constexpr int kChainCells = 16;

// One row of a window: each cell's Isg per heading and their minimum, the verdicts counted.
void CostmapRow(const PoseEvaluator& ev, const CostmapGrid& g, const CellWindow& win, int r, Costmap* cm,
                Verdicts* verdicts) {
  const maps::TerrainMap& map = ev.map();
  const bool chained = ev.UsesContactSet();
  std::vector<PoseVerdict> left(static_cast<size_t>(cm->headings));  // the cell to the left, per heading
  const int first = chained ? win.col0 - win.col0 % kChainCells : win.col0;
  for (int gc = first; gc < win.col0 + cm->width; ++gc) {
    const int c = gc - win.col0;  // < 0: a chain's cell left of the window
    if (chained && gc % kChainCells == 0) std::fill(left.begin(), left.end(), PoseVerdict{});
    // Cell centres from the grid's indices, so that a window's cells are the whole grid's.
    const double x = g.origin_xy.x() + (gc + 0.5) * g.resolution_m;
    const double y = g.origin_xy.y() + (win.row0 + r + 0.5) * g.resolution_m;
    if (map.SurfaceAt(x, y) == maps::kNoSurface) {  // unknown: no ground
      if (chained) std::fill(left.begin(), left.end(), PoseVerdict{});
      continue;
    }
    float worst = 1.0f;
    for (int k = 0; k < cm->headings; ++k) {
      PoseVerdict& v = left[static_cast<size_t>(k)];
      // From the cell to the left; at a chain's start, from this cell's previous heading.
      const PoseVerdict& near = v.rest_margins.empty() && k > 0 ? left[static_cast<size_t>(k - 1)] : v;
      v = chained ? ev.EvaluateNear(x, y, cm->YawRad(k), near) : ev.Evaluate(x, y, cm->YawRad(k));
      if (c < 0) continue;
      ++(*verdicts)[static_cast<size_t>(v.rejection)];
      const bool isg_verdict = v.valid() || v.rejection == Rejection::kBelowThreshold;
      const float value = isg_verdict ? static_cast<float>(v.isg) : 0.0f;
      const size_t at = (static_cast<size_t>(k) * cm->height + r) * cm->width + c;
      cm->isg[at] = value;
      cm->rejection[at] = static_cast<std::uint8_t>(v.rejection);
      worst = std::min(worst, value);
    }
    if (c >= 0) cm->worst[static_cast<size_t>(r) * cm->width + c] = worst;
  }
}

}  // namespace

Costmap ComputeCostmapWindow(const PoseEvaluator& ev, int headings, const CostmapGrid& g, const CellWindow& win,
                             int threads) {
  if (!(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m))
    throw std::invalid_argument("costmap: resolution must be > 0");
  if (headings < 1 || headings > 360) throw std::invalid_argument("costmap: headings must be in [1, 360]");
  if (win.row0 < 0 || win.col0 < 0 || win.rows < 0 || win.cols < 0 || win.row0 + win.rows > g.height ||
      win.col0 + win.cols > g.width)
    throw std::invalid_argument("costmap: window outside the grid");
  if (static_cast<double>(win.rows) * win.cols * headings > 5e7)
    throw std::invalid_argument("costmap: more than 50 M cells x headings: coarser resolution");
  const maps::TerrainMap& map = ev.map();
  Costmap cm;
  cm.resolution_m = g.resolution_m;
  cm.origin_xy = g.origin_xy + g.resolution_m * Eigen::Vector2d(win.col0, win.row0);
  cm.frame_origin_m = map.frame_origin_m();
  cm.width = win.cols;
  cm.height = win.rows;
  cm.headings = headings;
  const size_t cells = static_cast<size_t>(cm.width) * cm.height;
  cm.isg.assign(cells * headings, std::numeric_limits<float>::quiet_NaN());
  cm.worst.assign(cells, std::numeric_limits<float>::quiet_NaN());
  cm.rejection.assign(cells * headings, Costmap::kNoGround);
  // Rows to threads as they free up; each row's cells are written by its thread alone.
  const int n_threads = ThreadCount(threads);
  std::vector<Verdicts> verdicts(static_cast<size_t>(n_threads), Verdicts{});
  ParallelFor(cm.height, n_threads, [&](std::int64_t r, int worker) {
    CostmapRow(ev, g, win, static_cast<int>(r), &cm, &verdicts[static_cast<size_t>(worker)]);
  });
  for (const Verdicts& v : verdicts)
    for (size_t k = 0; k < v.size(); ++k) cm.verdicts[k] += v[k];
  return cm;
}

CellWindow WindowAround(const CostmapGrid& g, const Eigen::AlignedBox2d& changed_xy, double reach_m) {
  if (changed_xy.isEmpty() || !(reach_m >= 0.0)) return {};
  // Cell (r, c) is centred at origin + ((c + ½)·res, (r + ½)·res): the first and last index whose
  // centre lies in the box grown by the reach (a square around it holds the reach's disc).
  const auto first = [&](double v, double origin) { return static_cast<long>(std::ceil((v - origin) / g.resolution_m - 0.5)); };
  const auto last = [&](double v, double origin) { return static_cast<long>(std::floor((v - origin) / g.resolution_m - 0.5)); };
  const long c0 = std::max(0L, first(changed_xy.min().x() - reach_m, g.origin_xy.x()));
  const long c1 = std::min<long>(g.width - 1, last(changed_xy.max().x() + reach_m, g.origin_xy.x()));
  const long r0 = std::max(0L, first(changed_xy.min().y() - reach_m, g.origin_xy.y()));
  const long r1 = std::min<long>(g.height - 1, last(changed_xy.max().y() + reach_m, g.origin_xy.y()));
  if (c0 > c1 || r0 > r1) return {};
  return {static_cast<int>(r0), static_cast<int>(c0), static_cast<int>(r1 - r0 + 1), static_cast<int>(c1 - c0 + 1)};
}

void UpdateCostmapWindow(const PoseEvaluator& ev, const CostmapGrid& g, const CellWindow& win, int threads, Costmap* cm) {
  if (cm->width != g.width || cm->height != g.height || cm->resolution_m != g.resolution_m || cm->origin_xy != g.origin_xy)
    throw std::invalid_argument("costmap update: the costmap is not of this grid");
  const size_t cells = static_cast<size_t>(cm->width) * cm->height;
  if (cm->rejection.size() != cells * cm->headings || cm->isg.size() != cells * cm->headings || cm->worst.size() != cells)
    throw std::invalid_argument("costmap update: the costmap has no per-state rejections (computed by ComputeCostmap?)");
  if (win.rows == 0 || win.cols == 0) return;
  const Costmap part = ComputeCostmapWindow(ev, cm->headings, g, win, threads);
  for (int k = 0; k < cm->headings; ++k)
    for (int r = 0; r < win.rows; ++r)
      for (int c = 0; c < win.cols; ++c) {
        const size_t from = (static_cast<size_t>(k) * part.height + r) * part.width + c;
        const size_t to = (static_cast<size_t>(k) * cm->height + win.row0 + r) * cm->width + win.col0 + c;
        if (cm->rejection[to] != Costmap::kNoGround) --cm->verdicts[cm->rejection[to]];
        cm->isg[to] = part.isg[from];
        cm->rejection[to] = part.rejection[from];
      }
  for (int r = 0; r < win.rows; ++r)
    for (int c = 0; c < win.cols; ++c)
      cm->worst[static_cast<size_t>(win.row0 + r) * cm->width + win.col0 + c] = part.worst[static_cast<size_t>(r) * part.width + c];
  for (size_t k = 0; k < part.verdicts.size(); ++k) cm->verdicts[k] += part.verdicts[k];
}

}  // namespace slipnav::traversability
