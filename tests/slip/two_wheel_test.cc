// Two wheels plus the end effector (slip-model.md §8): I21 statics, the 4 → 2 wheel transition I15 and
// its failure with the printed signs I20.

#include <gtest/gtest.h>

#include <random>

#include "slipnav/slip/slip_index.h"
#include "test_util.h"

namespace slipnav::slip {
namespace {

using testing::Deg;
using testing::Replay;
using testing::RotationAA;

// A two-wheel configuration with the arm pointing away from the support line.
SlipInput RandomTwoWheel(std::mt19937_64& rng, SupportPair support) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const ContactCase cc = (support == SupportPair::kRear || support == SupportPair::kFront) ? ContactCase::kFront
                                                                                           : ContactCase::kRight;
  SlipInput in = testing::PlausibleRandom(rng, cc);
  in.contact_case = ContactCase::kTwoWheel;
  in.two_wheel = {support, u01(rng) < 0.5 ? 1 : 2};
  static constexpr double kAway[] = {0.0, 180.0, 90.0, -90.0};  // rear, front, right, left support
  in.arm.theta1_rad = Deg(kAway[static_cast<int>(support)] + 50.0 * u(rng));
  return in;
}

// I21: the global force balance and the moment about the support line vanish; μ, δ follow from
// eqs 44, 45. Checked in the world frame with cross products.
TEST(Invariants, I21_TwoWheelStatics) {
  std::mt19937_64 rng(41);
  int ok = 0;
  for (int n = 0; n < 8000; ++n) {
    const SupportPair support = static_cast<SupportPair>(n % 4);
    const SlipInput in = RandomTwoWheel(rng, support);
    const SlipResult r = EvaluateSlip(in);
    if (!r.ok()) continue;
    ++ok;
    const int sp = in.two_wheel.surface;
    const double mu = sp == 1 ? *r.mu1 : *r.mu2, N = sp == 1 ? *r.N_s1 : *r.N_s2;
    const double delta = sp == 1 ? *r.delta1_rad : *r.delta2_rad;
    EXPECT_EQ(sp == 1 ? r.mu2.has_value() : r.mu1.has_value(), false);
    const Eigen::Matrix3d Rc = RotationAA(in.robot_attitude);
    const Eigen::Vector3d F_pair = RotationAA(in.surfaces[sp - 1].attitude) *
                                   Eigen::Vector3d(N * mu * std::cos(delta), N * mu * std::sin(delta), N);
    const Eigen::Vector3d n_e = RotationAA(in.surfaces[in.ee.surface - 1].attitude).col(2);
    const Eigen::Vector3d F5 = *r.F5_N * n_e;
    const Eigen::Vector3d G(0, 0, -in.robot.weight_N);
    const double W = in.robot.weight_N;
    EXPECT_LT((F_pair + F5 + G).norm(), 1e-9 * W) << Replay(in);
    // Support line: through the support pair's contact points, along Yc (front/rear) or Xc.
    const RobotModel& rb = in.robot;
    const double dx = rb.wheel_radius_m * std::sin(in.robot_attitude.pitch_rad - in.surfaces[sp - 1].attitude.pitch_rad);
    Eigen::Vector3d P_C, axis_C;
    switch (support) {
      case SupportPair::kRear: P_C = {-rb.x_rear_m + dx, 0, 0}; axis_C = Eigen::Vector3d::UnitY(); break;
      case SupportPair::kFront: P_C = {rb.x_front_m + dx, 0, 0}; axis_C = Eigen::Vector3d::UnitY(); break;
      case SupportPair::kRight: P_C = {0, -rb.track_m / 2, 0}; axis_C = Eigen::Vector3d::UnitX(); break;
      case SupportPair::kLeft: P_C = {0, rb.track_m / 2, 0}; axis_C = Eigen::Vector3d::UnitX(); break;
    }
    const Eigen::Vector3d P = Rc * P_C;
    const double M = ((Rc * testing::CogC(in) - P).cross(G) + (Rc * testing::EeC(in) - P).cross(F5)).dot(Rc * axis_C);
    EXPECT_NEAR(M, 0.0, 1e-9 * W) << Replay(in);
    EXPECT_NEAR(*r.Isg, std::clamp(1.0 - mu / in.surfaces[sp - 1].mu_s, 0.0, 1.0), 1e-12);
  }
  EXPECT_GT(ok, 3000);
}

// I15 (4 → 2 wheels): as F5 rises to the eq-37 value, L2 → 0 and the four-wheel μ1, N_s1 equal
// the two-wheel values when δ1 is the eq-45 direction. I20: with the printed signs (literal_signs)
// the transition fails.
TEST(Invariants, I15_I20_FourToTwoWheelTransition) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  std::vector<double> literal_mismatch;
  for (int n = 0; n < 4000 && checked < 300; ++n) {
    SlipInput four = testing::PlausibleRandom(rng, ContactCase::kFront);
    four.arm.theta1_rad = Deg(40 * u(rng));  // arm forward, beyond the front pair
    four.options.combine = n % 2 ? CombineMode::kLoad : CombineMode::kSum;
    SlipInput two = four;
    two.contact_case = ContactCase::kTwoWheel;
    two.two_wheel = {SupportPair::kRear, 1};  // the front pair (on S2) lifts: eq 37
    const SlipResult r2 = EvaluateSlip(two);
    if (!r2.ok()) continue;
    four.ee.force_N = (1 - 1e-7) * *r2.F5_N;
    four.options.delta_override_rad = std::array<double, 2>{*r2.delta1_rad, RiseLine(four.surfaces[1].attitude)};
    const SlipResult r4 = EvaluateSlip(four);
    ASSERT_EQ(r4.status, SlipStatus::kOk) << Replay(four);
    const double W = four.robot.weight_N;
    EXPECT_NEAR(r4.four_wheel->load_z_s2, 0.0, 1e-5 * W) << Replay(four);
    EXPECT_NEAR(*r4.mu1, *r2.mu1, 1e-5 * (1 + *r2.mu1)) << Replay(four);
    EXPECT_NEAR(*r4.N_s1, *r2.N_s1, 1e-5 * W) << Replay(four);
    ++checked;
    // The printed signs: the same construction no longer unloads the S2 pair when F5x ≠ 0.
    if (std::abs(r2.F5_C->x()) < 0.05 * *r2.F5_N) continue;
    two.options.literal_signs = true;
    four.options.literal_signs = true;
    const SlipResult l2 = EvaluateSlip(two);
    if (!l2.ok()) continue;
    four.ee.force_N = (1 - 1e-7) * *l2.F5_N;
    const SlipResult l4 = EvaluateSlip(four);
    if (!l4.four_wheel) continue;
    literal_mismatch.push_back(std::abs(l4.four_wheel->load_z_s2) / W);
  }
  EXPECT_GE(checked, 300);
  ASSERT_GT(literal_mismatch.size(), 50u);
  // With the reconstructed signs the residual S2 load is < 1e-5 W (above); with the printed ones
  // it stays finite (0.15 W in the documented test case, where F5x is large).
  std::printf("literal signs: residual S2 load / W: p10 %.2e median %.2e max %.2e\n",
              testing::Quantile(literal_mismatch, 0.1), testing::Median(literal_mismatch),
              testing::Quantile(literal_mismatch, 1.0));
  EXPECT_GT(testing::Quantile(literal_mismatch, 0.1), 1e-3);
  EXPECT_GT(testing::Quantile(literal_mismatch, 1.0), 0.02);
}

// I20 on one configuration with a large F5x: the end effector on a surface pitched 20° from the robot.
TEST(Invariants, I20_PrintedSignsBreakTheTransition) {
  SlipInput four;
  four.contact_case = ContactCase::kFront;
  four.surfaces = {Surface{{0.0, 0.0}, 0.6}, Surface{{0.0, Deg(-20)}, 0.6}};
  four.robot_attitude = {0.0, 0.0};
  four.ee.surface = 2;
  four.arm = {0.0, four.robot.arm_d2c_m - 0.08};
  for (bool literal : {false, true}) {
    four.options.literal_signs = literal;
    SlipInput two = four;
    two.contact_case = ContactCase::kTwoWheel;
    two.two_wheel = {SupportPair::kRear, 1};
    const SlipResult r2 = EvaluateSlip(two);
    ASSERT_TRUE(r2.ok());
    four.ee.force_N = (1 - 1e-7) * *r2.F5_N;
    four.options.delta_override_rad = std::array<double, 2>{*r2.delta1_rad, 0.0};
    const SlipResult r4 = EvaluateSlip(four);
    ASSERT_TRUE(r4.four_wheel.has_value());
    const double residual = std::abs(r4.four_wheel->load_z_s2) / four.robot.weight_N;
    std::printf("literal_signs=%d: F5* = %.3f N, residual S2 load %.3e W\n", literal, *r2.F5_N, residual);
    if (literal) {
      EXPECT_GT(residual, 0.02);  // five orders of magnitude above the reconstructed signs
    } else {
      EXPECT_LT(residual, 1e-6);
    }
  }
}

// With the rule δ instead of the eq-45 direction the transition is discontinuous (I15, second
// part; documented |ΔIs1| median 4e-4, p90 0.013).
TEST(Invariants, I15_DiscontinuousWithRuleDelta) {
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> d;
  for (int n = 0; n < 6000; ++n) {
    SlipInput four = testing::PlausibleRandom(rng, ContactCase::kFront);
    four.arm.theta1_rad = Deg(40 * u(rng));
    SlipInput two = four;
    two.contact_case = ContactCase::kTwoWheel;
    two.two_wheel = {SupportPair::kRear, 1};
    const SlipResult r2 = EvaluateSlip(two);
    if (!r2.ok()) continue;
    four.ee.force_N = (1 - 1e-7) * *r2.F5_N;
    const SlipResult r4 = EvaluateSlip(four);
    if (!r4.ok()) continue;
    d.push_back(std::abs(*r4.Is1 - *r2.Is1));
  }
  ASSERT_GT(d.size(), 1000u);
  EXPECT_GT(testing::Quantile(d, 0.9), 1e-3);
  EXPECT_GT(*std::max_element(d.begin(), d.end()), 0.05);
}

}  // namespace
}  // namespace slipnav::slip
