// Raster contours: closing, largest component, hole filling, boundary tracing, simplification.

#include "boundary.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>

namespace slipnav::perception::internal {
namespace {

struct Raster {
  int w{0}, h{0};
  std::vector<char> v;
  char& at(int x, int y) { return v[static_cast<std::size_t>(y) * w + x]; }
  char get(int x, int y) const { return x < 0 || y < 0 || x >= w || y >= h ? 0 : v[static_cast<std::size_t>(y) * w + x]; }
};

// Separable square dilation (max) or erosion (min) of radius k: a window of 2k + 1 cells slid
// along each row, then down each column, counting the set cells in it (beyond the raster, clear
// for a dilation and set for an erosion), so that each cell costs the same whatever k.
void Morph(Raster* r, int k, bool dilate) {
  if (k <= 0) return;
  const int w = r->w, h = r->h, span = 2 * k + 1;
  const char outside = dilate ? 0 : 1;
  std::vector<char> t(r->v.size());
  std::vector<char> padded(static_cast<std::size_t>(w) + 2 * static_cast<std::size_t>(k), outside);
  for (int y = 0; y < h; ++y) {
    const char* row = r->v.data() + static_cast<std::size_t>(y) * w;
    std::copy(row, row + w, padded.begin() + k);
    char* out = t.data() + static_cast<std::size_t>(y) * w;
    int count = 0;
    for (int j = 0; j < 2 * k; ++j) count += padded[j];
    for (int x = 0; x < w; ++x) {
      count += padded[x + 2 * k];
      out[x] = dilate ? count > 0 : count == span;
      count -= padded[x];
    }
  }
  const std::vector<char> beyond(w, outside);
  const auto row_of = [&](int y) { return y < 0 || y >= h ? beyond.data() : t.data() + static_cast<std::size_t>(y) * w; };
  std::vector<std::int16_t> count(w, 0);  // 2k + 1 ≤ 32767
  for (int y = -k; y < k; ++y) {
    const char* q = row_of(y);
    for (int x = 0; x < w; ++x) count[x] = static_cast<std::int16_t>(count[x] + q[x]);
  }
  for (int y = 0; y < h; ++y) {
    const char* in = row_of(y + k);
    const char* gone = row_of(y - k);
    char* out = r->v.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const int c = count[x] + in[x];
      out[x] = dilate ? c > 0 : c == span;
      count[x] = static_cast<std::int16_t>(c - gone[x]);
    }
  }
}

double PointLineDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len = ab.norm();
  if (len == 0.0) return (p - a).norm();
  return std::abs(ab.x() * (p.y() - a.y()) - ab.y() * (p.x() - a.x())) / len;
}

void DouglasPeucker(const std::vector<Eigen::Vector2d>& p, std::size_t i, std::size_t j, double tol,
                    std::vector<char>* keep) {
  if (j <= i + 1) return;
  double best = -1.0;
  std::size_t k = i;
  for (std::size_t m = i + 1; m < j; ++m) {
    const double d = PointLineDistance(p[m], p[i], p[j]);
    if (d > best) {
      best = d;
      k = m;
    }
  }
  if (best > tol) {
    (*keep)[k] = 1;
    DouglasPeucker(p, i, k, tol, keep);
    DouglasPeucker(p, k, j, tol, keep);
  }
}

}  // namespace

double SignedArea(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

std::vector<Eigen::Vector2d> SimplifyClosed(const std::vector<Eigen::Vector2d>& poly, double tol) {
  if (poly.size() <= 3) return poly;
  std::size_t far = 0;
  double best = -1.0;
  for (std::size_t i = 1; i < poly.size(); ++i) {
    const double d = (poly[i] - poly[0]).squaredNorm();
    if (d > best) {
      best = d;
      far = i;
    }
  }
  std::vector<Eigen::Vector2d> ring(poly);
  ring.push_back(poly[0]);
  std::vector<char> keep(ring.size(), 0);
  keep[0] = keep[far] = keep.back() = 1;
  DouglasPeucker(ring, 0, far, tol, &keep);
  DouglasPeucker(ring, far, ring.size() - 1, tol, &keep);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i)
    if (keep[i]) out.push_back(ring[i]);
  return out.size() >= 3 ? out : poly;
}

namespace {

// The contour of component `id` of `comp` (a w × h raster), traced along cell sides with the
// component on the left from the bottom side of its lowest-leftmost cell (sx, sy), in raster
// coordinates.
std::vector<Eigen::Vector2d> Trace(const std::vector<int>& comp, int w, int h, int id, int sx, int sy) {
  auto in = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && comp[static_cast<std::size_t>(y) * w + x] == id;
  };
  const int dirs[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};  // E N W S (counter-clockwise order)
  int px = sx, py = sy, d = 0;
  std::vector<Eigen::Vector2d> poly;
  const std::size_t limit = 8 * comp.size() + 16;
  for (std::size_t step = 0; step < limit; ++step) {
    if (step > 0 && px == sx && py == sy && d == 0) break;  // back at the start, heading as at the start
    const int dx = dirs[d][0], dy = dirs[d][1];
    const int lx = -dy, ly = dx;  // left normal
    // Cells ahead-left and ahead-right of the vertex: floor(P + d/2 ± l/2).
    const int alx = static_cast<int>(std::floor(px + 0.5 * dx + 0.5 * lx));
    const int aly = static_cast<int>(std::floor(py + 0.5 * dy + 0.5 * ly));
    const int arx = static_cast<int>(std::floor(px + 0.5 * dx - 0.5 * lx));
    const int ary = static_cast<int>(std::floor(py + 0.5 * dy - 0.5 * ly));
    const bool L = in(alx, aly), R = in(arx, ary);
    if (!L) {
      poly.emplace_back(px, py);
      d = (d + 1) % 4;
    } else if (R) {
      poly.emplace_back(px, py);
      d = (d + 3) % 4;
    } else {
      px += dx;
      py += dy;
    }
  }
  // The start vertex may sit mid-side; drop vertices where the direction does not change.
  std::vector<Eigen::Vector2d> clean;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (!clean.empty() && (clean.back() - poly[i]).squaredNorm() == 0.0) continue;
    clean.push_back(poly[i]);
  }
  while (clean.size() > 1 && (clean.front() - clean.back()).squaredNorm() == 0.0) clean.pop_back();
  return clean;
}

}  // namespace

Contours OuterContours(const std::vector<Eigen::Vector2i>& cells, int close_cells, double tolerance_cells,
                       std::size_t min_cells) {
  Contours out;
  out.cell_component.assign(cells.size(), -1);
  if (cells.empty()) return out;
  Eigen::Vector2i lo = cells.front(), hi = cells.front();
  for (const auto& c : cells) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const int pad = close_cells + 2;
  Raster r;
  r.w = hi.x() - lo.x() + 1 + 2 * pad;
  r.h = hi.y() - lo.y() + 1 + 2 * pad;
  r.v.assign(static_cast<std::size_t>(r.w) * r.h, 0);
  auto index = [&](const Eigen::Vector2i& c) {
    return static_cast<std::size_t>(c.y() - lo.y() + pad) * r.w + static_cast<std::size_t>(c.x() - lo.x() + pad);
  };
  for (const auto& c : cells) r.v[index(c)] = 1;
  Morph(&r, close_cells, true);
  Morph(&r, close_cells, false);
  // 4-connected components, with their sizes. (A closing may clear a lone cell: it is in none.)
  std::vector<int> comp(r.v.size(), -1);
  std::vector<std::size_t> size;
  std::vector<int> first;  // each component's lowest-leftmost cell: the first the raster order meets
  std::deque<int> q;
  for (int i = 0; i < static_cast<int>(r.v.size()); ++i) {
    if (!r.v[i] || comp[i] >= 0) continue;
    const int id = static_cast<int>(size.size());
    size.push_back(0);
    first.push_back(i);
    comp[i] = id;
    q.assign(1, i);
    while (!q.empty()) {
      const int c = q.front();
      q.pop_front();
      ++size[id];
      const int x = c % r.w, y = c / r.w;
      const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& n : nb) {
        if (!r.get(n[0], n[1])) continue;
        const int k = n[1] * r.w + n[0];
        if (comp[k] < 0) {
          comp[k] = id;
          q.push_back(k);
        }
      }
    }
  }
  // Largest first (ties by raster order, so the order is deterministic).
  std::vector<int> order(size.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> rank(size.size(), -1);
  for (const int id : order) {
    if (size[id] < std::max<std::size_t>(min_cells, 1) && !out.outer.empty()) break;
    std::vector<Eigen::Vector2d> contour = Trace(comp, r.w, r.h, id, first[id] % r.w, first[id] / r.w);
    for (auto& p : contour) p += Eigen::Vector2d(lo.x() - pad, lo.y() - pad);
    rank[id] = static_cast<int>(out.outer.size());
    out.outer.push_back(SimplifyClosed(contour, tolerance_cells));
  }
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const int id = comp[index(cells[k])];
    out.cell_component[k] = id < 0 ? -1 : rank[id];
  }
  return out;
}

}  // namespace slipnav::perception::internal
