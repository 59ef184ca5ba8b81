// Automatic levelling: RANSAC for the floor plane.
//
// Hypotheses are planes through three sampled points whose normal lies within the allowed tilt of
// the up guess. On a real scan the floor may hold a few per cent of the returns (a cambered road
// is planar within 3 cm only in strips), and three points all on it come up once in w⁻³ draws, so
// many hypotheses are needed: k = log(1 − p) / log(1 − w³) of them find a plane holding the share w
// with probability p = 0.99 (Fischler & Bolles), up to 20 000. Each is first scored on a fixed
// random subset of 2000 points (preemptive scoring, Nistér 2003); the 16 best are scored on the
// whole subsample, and the winner is refitted by least squares to its inliers, twice, with the
// inliers recomputed.

#include "level.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Eigenvalues>

#include "slipnav/common/parallel.h"
#include "slipnav/perception/cloud.h"

namespace slipnav::perception::internal {
namespace {

constexpr double kInlierDistanceM = 0.03;
constexpr std::size_t kMaxPoints = 50000;
constexpr std::size_t kScoringPoints = 2000;  // the preemptive subset
constexpr std::size_t kFinalists = 16;        // hypotheses scored on the whole subsample
constexpr int kMaxHypotheses = 20000;
constexpr int kMaxSamples = 5 * kMaxHypotheses;  // draws, counting those off the allowed tilt
constexpr double kConfidence = 0.99;
constexpr std::size_t kMinInliers = 50;

// The subsample as one array per axis, centred, so that the scoring loop vectorises.
struct Sample {
  std::vector<float> x, y, z;
  std::size_t size() const { return x.size(); }
  Eigen::Vector3f At(std::size_t i) const { return {x[i], y[i], z[i]}; }
};

Sample Subsample(const std::vector<Eigen::Vector3f>& points, Eigen::Vector3d* centre) {
  const std::size_t step = std::max<std::size_t>(1, points.size() / kMaxPoints);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); i += step, ++n) sum += points[i].cast<double>();
  *centre = n > 0 ? Eigen::Vector3d(sum / static_cast<double>(n)) : Eigen::Vector3d::Zero();
  Sample s;
  s.x.reserve(n);
  s.y.reserve(n);
  s.z.reserve(n);
  for (std::size_t i = 0; i < points.size(); i += step) {
    const Eigen::Vector3d p = points[i].cast<double>() - *centre;
    s.x.push_back(static_cast<float>(p.x()));
    s.y.push_back(static_cast<float>(p.y()));
    s.z.push_back(static_cast<float>(p.z()));
  }
  return s;
}

// Points within kInlierDistanceM of the plane n·p = d (Eigen's arrays: vectorised).
std::size_t CountInliers(const Sample& s, const Eigen::Vector3f& n, float d) {
  using Array = Eigen::Map<const Eigen::ArrayXf>;
  const auto size = static_cast<Eigen::Index>(s.size());
  const Array x(s.x.data(), size), y(s.y.data(), size), z(s.z.data(), size);
  return static_cast<std::size_t>(
      ((n.x() * x + n.y() * y + n.z() * z - d).abs() < static_cast<float>(kInlierDistanceM)).count());
}

// The least-squares plane of the inliers of n·p = d: the smallest principal axis of their scatter.
void Refit(const Sample& s, Eigen::Vector3f* n, float* d) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Eigen::Vector3f p = s.At(i);
    if (std::abs(n->dot(p) - *d) >= kInlierDistanceM) continue;
    const Eigen::Vector3d q = p.cast<double>();
    sum += q;
    outer += q * q.transpose();
    ++count;
  }
  if (count < 3) return;
  const Eigen::Vector3d mean = sum / static_cast<double>(count);
  const Eigen::Matrix3d scatter = outer / static_cast<double>(count) - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  Eigen::Vector3d normal = eig.eigenvectors().col(0);
  if (normal.dot(n->cast<double>()) < 0.0) normal = -normal;
  *n = normal.cast<float>();
  *d = static_cast<float>(normal.dot(mean));
}

// A plane n·p = d and its inlier count.
struct Plane {
  Eigen::Vector3f n;
  float d{0.0f};
  std::size_t inliers{0};
};

// kScoringPoints points of `s` drawn at random (all of them when it has no more).
Sample ScoringSubset(const Sample& s, std::mt19937* rng) {
  if (s.size() <= kScoringPoints) return s;
  Sample sub;
  for (std::size_t k = 0; k < kScoringPoints; ++k) {
    const std::size_t i = (*rng)() % s.size();
    sub.x.push_back(s.x[i]);
    sub.y.push_back(s.y[i]);
    sub.z.push_back(s.z[i]);
  }
  return sub;
}

// Keeps the kFinalists planes of most inliers, best first.
void KeepBest(const Plane& p, std::vector<Plane>* best) {
  if (best->size() == kFinalists && p.inliers <= best->back().inliers) return;
  auto at = std::upper_bound(best->begin(), best->end(), p,
                             [](const Plane& a, const Plane& b) { return a.inliers > b.inliers; });
  best->insert(at, p);
  if (best->size() > kFinalists) best->pop_back();
}

}  // namespace

Eigen::Vector3d EstimateUp(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& guess,
                           double max_tilt_rad, int threads) {
  Eigen::Vector3d centre;
  const Sample s = Subsample(points, &centre);
  const Eigen::Vector3f axis = guess.normalized().cast<float>();
  const float min_cos = static_cast<float>(std::cos(max_tilt_rad));
  std::mt19937 rng(42);  // fixed seed: the same cloud gives the same up direction
  const Sample scoring = ScoringSubset(s, &rng);
  std::vector<Plane> finalists;
  double needed = kMaxHypotheses;
  int hypotheses = 0;
  // The draws do not depend on the scores: a batch of hypotheses is drawn in the generator's
  // order, scored on threads, then taken in that order until as many as needed are (those drawn
  // beyond are dropped), as one hypothesis after the other would be.
  constexpr std::size_t kBatch = 256;
  std::vector<Plane> batch;
  int draw = 0;
  while (s.size() >= 3 && draw < kMaxSamples && hypotheses < needed) {
    batch.clear();
    for (; draw < kMaxSamples && batch.size() < kBatch; ++draw) {
      const std::size_t i = rng() % s.size(), j = rng() % s.size(), k = rng() % s.size();
      if (i == j || j == k || i == k) continue;
      Eigen::Vector3f n = (s.At(j) - s.At(i)).cross(s.At(k) - s.At(i));
      const float len = n.norm();
      if (!(len > 1e-6f)) continue;  // collinear (or coincident) points
      n /= len;
      if (n.dot(axis) < 0.0f) n = -n;
      if (n.dot(axis) < min_cos) continue;  // off the allowed tilt: not a hypothesis
      batch.push_back({n, n.dot(s.At(i)), 0});
    }
    ParallelFor(static_cast<std::int64_t>(batch.size()), ThreadCount(threads),
                [&](std::int64_t h, int) { batch[h].inliers = CountInliers(scoring, batch[h].n, batch[h].d); });
    for (const Plane& p : batch) {
      if (!(hypotheses < needed)) break;
      ++hypotheses;
      const bool new_best = finalists.empty() || p.inliers > finalists.front().inliers;
      KeepBest(p, &finalists);
      if (!new_best) continue;
      const double w = static_cast<double>(p.inliers) / static_cast<double>(scoring.size());
      const double miss = 1.0 - w * w * w;
      needed = miss <= 0.0 ? 0.0 : std::min<double>(kMaxHypotheses, std::log(1.0 - kConfidence) / std::log(miss));
    }
  }
  ParallelFor(static_cast<std::int64_t>(finalists.size()), ThreadCount(threads),
              [&](std::int64_t f, int) { finalists[f].inliers = CountInliers(s, finalists[f].n, finalists[f].d); });
  Plane best;
  for (const Plane& p : finalists)
    if (p.inliers > best.inliers) best = p;
  if (best.inliers < kMinInliers)
    throw InputError("automatic levelling found no floor plane within the allowed tilt of the up guess");
  for (int pass = 0; pass < 2; ++pass) Refit(s, &best.n, &best.d);
  Eigen::Vector3d up = best.n.cast<double>().normalized();
  if (up.dot(guess) < 0.0) up = -up;
  return up;
}

}  // namespace slipnav::perception::internal
