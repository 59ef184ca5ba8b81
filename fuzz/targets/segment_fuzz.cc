// Fuzz target of the perception pipeline: the bytes describe a terrain of up to four tilted,
// bounded planes, sampled on a jittered grid, plus stray points; one Segmenter is kept across all
// inputs (its block pool is reused by clouds of every size). Every input gives a terrain map that
// keeps the pipeline's promises or an InputError; never a crash, a leak, a hang or a NaN.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fuzz_support.h"
#include "slipnav/perception/pipeline.h"

namespace {

// Reads the input a byte at a time; zeros once it runs out.
struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at{0};
  std::uint8_t Next() { return at < size ? data[at++] : 0; }
  double Unit() { return Next() / 255.0; }  // [0, 1]
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipnav;
  static perception::Segmenter segmenter;  // kept across inputs, as in a stream
  Bytes in{data, size};
  perception::Cloud cloud;
  // The planes first (nine bytes each), then the points: the jitter comes from a generator seeded
  // by a byte, so that the bytes after the planes are stray points.
  struct Plane {
    double tilt, azimuth, x0, y0, w, h, z0, step, noise;
  };
  std::vector<Plane> planes(1 + in.Next() % 4);
  for (Plane& k : planes)
    k = {1.4 * in.Unit(), 6.3 * in.Unit(),                                   // up to 80° from level
         8.0 * in.Unit() - 4.0, 8.0 * in.Unit() - 4.0, 0.2 + 2.0 * in.Unit(), 0.2 + 2.0 * in.Unit(),
         2.0 * in.Unit() - 1.0, 0.03 + 0.06 * in.Unit(), 0.02 * in.Unit()};  // ≤ 5 400 points a plane
  std::uint32_t state = 2463534242u + in.Next();
  auto jitter = [&state] {  // xorshift32 in [−0.5, 0.5]
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state / 4294967295.0 - 0.5;
  };
  for (const Plane& k : planes) {
    const Eigen::Vector3d n(std::sin(k.tilt) * std::cos(k.azimuth), std::sin(k.tilt) * std::sin(k.azimuth), std::cos(k.tilt));
    for (double x = k.x0; x < k.x0 + k.w; x += k.step)
      for (double y = k.y0; y < k.y0 + k.h; y += k.step) {
        const double z = k.z0 - (n.x() * (x - k.x0) + n.y() * (y - k.y0)) / n.z() + k.noise * jitter();
        if (std::isfinite(z) && std::abs(z) < 50.0) cloud.points.emplace_back(float(x), float(y), float(z));
      }
  }
  // Whatever bytes are left: stray points.
  while (in.at + 3 <= in.size)
    cloud.points.emplace_back(float(8.0 * in.Unit() - 4.0), float(8.0 * in.Unit() - 4.0), float(4.0 * in.Unit() - 2.0));
  if (cloud.points.empty()) return 0;
  try {
    const perception::SegmentResult r = segmenter.Segment(cloud);
    const auto& surfaces = r.map.surfaces();
    fuzz::Require(!surfaces.empty(), "a terrain map is returned only with surfaces");
    fuzz::Require(r.point_surface.size() == cloud.points.size(), "one label per point");
    for (const std::int32_t s : r.point_surface)
      fuzz::Require(s >= -1 && s < static_cast<std::int32_t>(surfaces.size()), "labels name a surface");
    for (const auto& s : surfaces) {
      fuzz::Require(s.n_W.allFinite() && std::abs(s.n_W.norm() - 1.0) < 1e-6, "unit normals");
      fuzz::Require(std::isfinite(s.offset_m) && std::isfinite(s.area_m2) && s.area_m2 > 0.0, "finite offset and area");
      fuzz::Require(s.boundary_W.size() >= 3, "a boundary polygon");
      for (const auto& q : s.boundary_W) fuzz::Require(q.allFinite(), "finite boundary");
      fuzz::Require(std::isfinite(s.fit_rms_m) && s.fit_rms_m >= 0.0, "a finite fit RMS");
      fuzz::Require(s.normal_covariance.allFinite(), "a finite normal covariance");
    }
    for (const auto& e : r.map.edges()) {
      fuzz::Require(e.a_W.allFinite() && e.b_W.allFinite() && std::isfinite(e.dihedral_rad), "finite edges");
      fuzz::Require(e.surface1 >= 0 && e.surface2 >= 0 && e.surface1 < static_cast<std::int32_t>(surfaces.size()) &&
                        e.surface2 < static_cast<std::int32_t>(surfaces.size()),
                    "edges name surfaces");
    }
    for (const auto& p : r.occupancy.occupied_W) fuzz::Require(p.allFinite(), "finite occupied cells");
  } catch (const perception::InputError&) {
    // a clear refusal: nothing usable in the cloud
  }
  return 0;
}
