// The shared voxel grid.

#include "voxel_grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace slipnav::perception::internal {

PlaneFit FitPlane(const Moments& m) {
  PlaneFit f;
  if (m.n < 3.0) return f;
  f.centroid = m.Mean();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(m.Scatter());
  f.lambda = es.eigenvalues().cwiseMax(0.0);
  f.eigvec = es.eigenvectors();
  Eigen::Vector3d n = f.eigvec.col(0);
  if (n.z() < 0.0 || (n.z() == 0.0 && (n.x() < 0.0 || (n.x() == 0.0 && n.y() < 0.0)))) n = -n;
  f.n = n.normalized();
  f.d = -f.n.dot(f.centroid);
  // Not on a line: the middle eigenvalue is a real spread.
  f.valid = f.lambda(1) > 1e-10 * std::max(1.0, f.lambda(2)) && std::isfinite(f.d);
  return f;
}

void KeyIndex::Reserve(std::size_t n) {
  std::size_t cap = 16;
  while (cap < 2 * n) cap *= 2;
  keys_.assign(cap, std::numeric_limits<std::uint64_t>::max());
  values_.assign(cap, -1);
  size_ = 0;
  shift_ = 64 - static_cast<int>(std::log2(static_cast<double>(cap)));
}

void KeyIndex::Grow() {
  std::vector<std::uint64_t> k = std::move(keys_);
  std::vector<std::int32_t> v = std::move(values_);
  Reserve(k.size());  // doubles: capacity ≥ 2 × old capacity
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (v[i] < 0) continue;
    bool ins;
    FindOrInsert(k[i], v[i], &ins);
  }
}

std::int32_t KeyIndex::FindOrInsert(std::uint64_t key, std::int32_t next, bool* inserted) {
  if (keys_.empty() || 2 * (size_ + 1) > keys_.size()) Grow();
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t s = Slot(key);; s = (s + 1) & mask) {
    if (values_[s] < 0) {
      keys_[s] = key;
      values_[s] = next;
      ++size_;
      *inserted = true;
      return next;
    }
    if (keys_[s] == key) {
      *inserted = false;
      return values_[s];
    }
  }
}

std::int32_t KeyIndex::Find(std::uint64_t key) const {
  if (keys_.empty()) return -1;
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t s = Slot(key);; s = (s + 1) & mask) {
    if (values_[s] < 0) return -1;
    if (keys_[s] == key) return values_[s];
  }
}

void BuildVoxelGrid(const std::vector<Eigen::Vector3f>& pts, const std::vector<char>& keep,
                    const std::vector<float>& mu_s, double voxel_m, VoxelGrid* g) {
  g->size = voxel_m;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!keep[i]) continue;
    const Eigen::Vector3d p = pts[i].cast<double>();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  g->origin = lo - Eigen::Vector3d::Constant(voxel_m);
  const Eigen::Vector3d cells = (hi - g->origin) / voxel_m;
  if ((cells.array() > kMaxCells - 2).any())
    throw std::invalid_argument("the cloud spans " + std::to_string((hi - lo).maxCoeff()) + " m: more than 2^21 voxels of " +
                                std::to_string(voxel_m) + " m along an axis (crop it, or use larger voxels)");
  const bool with_mu = mu_s.size() == pts.size() && !mu_s.empty();
  g->index.Reserve(pts.size() / 4 + 16);
  g->point_voxel.assign(pts.size(), -1);
  g->ijk.clear();
  g->moments.clear();
  const double inv = 1.0 / voxel_m;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!keep[i]) continue;
    const Eigen::Vector3d p = pts[i].cast<double>() - g->origin;
    const int ix = static_cast<int>(p.x() * inv), iy = static_cast<int>(p.y() * inv), iz = static_cast<int>(p.z() * inv);
    bool inserted;
    const std::int32_t v = g->index.FindOrInsert(PackKey(ix, iy, iz), static_cast<std::int32_t>(g->ijk.size()), &inserted);
    if (inserted) {
      g->ijk.emplace_back(ix, iy, iz);
      g->moments.emplace_back();
    }
    Moments& m = g->moments[v];
    m.n += 1.0;
    m.s += p;
    m.ss.noalias() += p * p.transpose();
    if (with_mu) {
      m.mu_sum += mu_s[i];
      m.mu_n += 1.0;
    }
    g->point_voxel[i] = v;
  }
}

void BuildNeighbours(double radius_m, VoxelGrid* g) {
  const int r = static_cast<int>(std::ceil(radius_m / g->size - 1e-9));
  const double r2 = (radius_m / g->size) * (radius_m / g->size) + 1e-9;
  std::vector<Eigen::Vector3i> offsets;
  for (int dx = -r; dx <= r; ++dx)
    for (int dy = -r; dy <= r; ++dy)
      for (int dz = -r; dz <= r; ++dz)
        if ((dx || dy || dz) && dx * dx + dy * dy + dz * dz <= r2) offsets.emplace_back(dx, dy, dz);
  const std::size_t n = g->Size();
  g->nb_start.assign(n + 1, 0);
  g->nb.clear();
  g->nb.reserve(n * 16);
  for (std::size_t v = 0; v < n; ++v) {
    const Eigen::Vector3i& c = g->ijk[v];
    for (const auto& o : offsets) {
      const std::int32_t u = g->Find(c.x() + o.x(), c.y() + o.y(), c.z() + o.z());
      if (u >= 0) g->nb.push_back(u);
    }
    g->nb_start[v + 1] = static_cast<std::int32_t>(g->nb.size());
  }
}

}  // namespace slipnav::perception::internal
