// Automatic levelling (perception/src/level.h), white-box: a floor holding a few per cent of the
// points among clutter, as on a real scan.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "level.h"

namespace slipnav::perception::internal {
namespace {

TEST(Levelling, FindsAFloorOfAFewPerCentOfThePointsTheSameOnAnyThreadCount) {
  // 40 000 points: 4 % on a floor tilted 3° about x (within 1 cm), the rest anywhere in a 20 m ×
  // 20 m × 5 m box. So few floor points take the full 20 000 hypotheses, scored in many batches.
  const double tilt = 3.0 * M_PI / 180.0;
  const Eigen::Vector3d up_true(0.0, -std::sin(tilt), std::cos(tilt));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-10.0, 10.0), uz(-2.5, 2.5), un(-0.01, 0.01);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 40000; ++i) {
    const double x = ux(rng), y = ux(rng);
    const double z = i % 25 == 0 ? y * std::tan(tilt) + un(rng) : uz(rng);
    points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  }
  const Eigen::Vector3d one = EstimateUp(points, Eigen::Vector3d::UnitZ(), 10.0 * M_PI / 180.0, 1);
  EXPECT_LT(std::acos(std::min(1.0, one.dot(up_true))), 0.5 * M_PI / 180.0) << one.transpose();
  for (const int threads : {2, 3}) {
    const Eigen::Vector3d more = EstimateUp(points, Eigen::Vector3d::UnitZ(), 10.0 * M_PI / 180.0, threads);
    EXPECT_EQ(more, one) << threads << " threads";
  }
}

}  // namespace
}  // namespace slipnav::perception::internal
