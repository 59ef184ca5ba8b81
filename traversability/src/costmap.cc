// Slip costmaps.

#include "slipnav/traversability/costmap.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace slipnav::traversability {

double Costmap::YawRad(int k) const { return 2.0 * slip::kPi * k / headings; }

Costmap ComputeCostmap(const PoseEvaluator& ev, const CostmapOptions& o) {
  if (!(o.resolution_m > 0.0) || !std::isfinite(o.resolution_m))
    throw std::invalid_argument("costmap: resolution must be > 0");
  if (o.headings < 1 || o.headings > 360) throw std::invalid_argument("costmap: headings must be in [1, 360]");
  const maps::TerrainMap& map = ev.map();
  Costmap cm;
  cm.origin_xy = map.min_xy();
  cm.resolution_m = o.resolution_m;
  const Eigen::Vector2d ext = map.max_xy() - map.min_xy();
  const double w = std::ceil(ext.x() / o.resolution_m), h = std::ceil(ext.y() / o.resolution_m);
  if (w * h * o.headings > 5e7) throw std::invalid_argument("costmap: more than 50 M cells x headings: coarser resolution");
  cm.width = std::max(1, static_cast<int>(w));
  cm.height = std::max(1, static_cast<int>(h));
  cm.headings = o.headings;
  const size_t cells = static_cast<size_t>(cm.width) * cm.height;
  cm.isg.assign(cells * o.headings, std::numeric_limits<float>::quiet_NaN());
  cm.worst.assign(cells, std::numeric_limits<float>::quiet_NaN());
  for (int r = 0; r < cm.height; ++r)
    for (int c = 0; c < cm.width; ++c) {
      const double x = cm.origin_xy.x() + (c + 0.5) * o.resolution_m, y = cm.origin_xy.y() + (r + 0.5) * o.resolution_m;
      if (map.SurfaceAt(x, y) == maps::kNoSurface) continue;  // unknown: no ground
      float worst = 1.0f;
      for (int k = 0; k < o.headings; ++k) {
        const PoseVerdict v = ev.Evaluate(x, y, cm.YawRad(k));
        ++cm.verdicts[static_cast<size_t>(v.rejection)];
        const bool isg_verdict = v.valid() || v.rejection == Rejection::kBelowThreshold;
        const float value = isg_verdict ? static_cast<float>(v.isg) : 0.0f;
        cm.isg[(static_cast<size_t>(k) * cm.height + r) * cm.width + c] = value;
        worst = std::min(worst, value);
      }
      cm.worst[static_cast<size_t>(r) * cm.width + c] = worst;
    }
  return cm;
}

}  // namespace slipnav::traversability
