// A surface's attitude in a robot's heading frame, against closed forms and the slip core.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "slipnav/slip/slip_index.h"
#include "slipnav/traversability/surface_attitude.h"

namespace slipnav::traversability {
namespace {

constexpr double kDeg = slip::kPi / 180.0;

TEST(SurfaceAttitude, RampSeenFromTwoHeadings) {
  const double s = 12 * kDeg;
  const Eigen::Vector3d n(-std::sin(s), 0.0, std::cos(s));  // rises along +x
  const slip::Attitude ahead = SurfaceAttitudeForHeading(n, 0.0);
  EXPECT_NEAR(ahead.pitch_rad, -s, 1e-15);  // nose up is φ < 0 (conventions.h)
  EXPECT_NEAR(ahead.roll_rad, 0.0, 1e-15);
  const slip::Attitude across = SurfaceAttitudeForHeading(n, 90 * kDeg);  // facing +y: rises to the right
  EXPECT_NEAR(across.roll_rad, -s, 1e-15);  // right side up is α < 0
  EXPECT_NEAR(across.pitch_rad, 0.0, 1e-15);
}

TEST(SurfaceAttitude, NormalIsRecoveredInTheHeadingFrame) {
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(0.6 * u(rng), 0.6 * u(rng), 1.0).normalized();
    const double yaw = slip::kPi * u(rng);
    const slip::Attitude a = SurfaceAttitudeForHeading(n, yaw);
    // R_z(yaw)·R(α, φ)·e_z must give back n (the slip core's attitude, yawed into the world).
    const Eigen::Vector3d back = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * slip::NormalInWorld(a);
    EXPECT_LT((back - n).norm(), 1e-12);
    // The single-plane slip index does not depend on the heading (slip-model.md I4 with combine = load).
    slip::SlipOptions opt;
    opt.combine = slip::CombineMode::kLoad;
    const slip::SlipResult r = slip::EvaluateSlip(slip::MakeSingleSurfaceInput(slip::Surface{a, 0.9}, {}, opt));
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(*r.mu1, std::tan(std::acos(n.z())), 1e-9);
  }
}

}  // namespace
}  // namespace slipnav::traversability
