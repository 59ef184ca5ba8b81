// All four wheels (or two wheels and the end effector) on one plane: closed forms of slip-model.md §11
// (I4–I8, I12, I18, I22) and the friction-measurement oracle of §12.1.

#include <gtest/gtest.h>

#include <random>

#include "slipnav/slip/slip_index.h"
#include "test_util.h"

namespace slipnav::slip {
namespace {

using testing::Deg;
using testing::Replay;

constexpr ContactCase kFourWheelCases[] = {ContactCase::kFront, ContactCase::kRight, ContactCase::kRear,
                                           ContactCase::kLeft};

SlipInput Plane(const Attitude& a, double mu_s, ContactCase cc, CombineMode combine = CombineMode::kSum) {
  SlipInput in = MakeSingleSurfaceInput(Surface{a, mu_s});
  in.contact_case = cc;
  in.options.combine = combine;
  return in;
}

// Distance from the blind direction of the paper's x + y sum (I12): the friction direction ε in the
// robot frame (= the surface frame here) must not be perpendicular to (1, 1).
double BlindMeasure(const Attitude& a) {
  const double eps = RiseLine(a);
  return std::abs(std::cos(eps) + std::sin(eps)) / std::sqrt(2.0);
}

// I4: single plane, F5 = 0, μs1 = μs2: μ = tan θ, Is = 1 − tan θ/μs, ΣN = W cos θ, res_x = res_y = 0.
TEST(Invariants, I4_SinglePlaneClosedForm) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int tested = 0;
  for (int n = 0; n < 3000; ++n) {
    const Attitude a{Deg(30 * u(rng)), Deg(30 * u(rng))};
    const double theta = Inclination(a);
    if (theta < Deg(1.5)) continue;  // rules 0/2 (horizontal) are not the single-plane rule
    for (ContactCase cc : kFourWheelCases) {
      for (CombineMode cm : {CombineMode::kSum, CombineMode::kLoad}) {
        if (cm == CombineMode::kSum && BlindMeasure(a) < 0.05) continue;  // ill-conditioned near I12
        const SlipInput in = Plane(a, 0.9, cc, cm);
        const SlipResult r = EvaluateSlip(in);
        ASSERT_TRUE(r.ok()) << ToString(r.status) << " " << Replay(in);
        const double W = in.robot.weight_N;
        EXPECT_NEAR(*r.mu1, std::tan(theta), 1e-9) << Replay(in);
        EXPECT_NEAR(*r.mu2, std::tan(theta), 1e-9);
        EXPECT_NEAR(*r.Is1, std::max(0.0, 1 - std::tan(theta) / 0.9), 1e-9);
        EXPECT_NEAR(*r.Isg, std::max(0.0, 1 - std::tan(theta) / 0.9), 1e-9);
        EXPECT_NEAR(*r.N_s1 + *r.N_s2, W * std::cos(theta), 1e-9 * W);
        const auto& res = *r.four_wheel->residuals;
        EXPECT_NEAR(res[0], 0.0, 1e-9 * W);
        EXPECT_NEAR(res[1], 0.0, 1e-9 * W);
        // Independent world-frame statics: the whole force balance vanishes.
        const auto b = testing::FourWheelWorldBalance(in, r);
        EXPECT_LT(b.force_W.norm(), 1e-9 * W) << Replay(in);
        EXPECT_NEAR(b.moment_about_S1_line, 0.0, 1e-9 * W);
        ++tested;
      }
    }
  }
  EXPECT_GT(tested, 15000);
}

// I5: single plane with μs1 ≠ μs2: Is1 = Is2 = 1 − W sin θ/(μs1·N_s1 + μs2·N_s2).
TEST(Invariants, I5_SinglePlaneDifferentFriction) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    const Attitude a{Deg(20 * u(rng)), Deg(20 * u(rng))};
    if (Inclination(a) < Deg(1.5) || BlindMeasure(a) < 0.05) continue;
    SlipInput in = Plane(a, 0.4 + u01(rng), kFourWheelCases[n % 4]);
    in.surfaces[1].mu_s = 0.4 + u01(rng);
    const SlipResult r = EvaluateSlip(in);
    ASSERT_TRUE(r.ok()) << Replay(in);
    const double W = in.robot.weight_N, theta = Inclination(a);
    const double expected = 1.0 - W * std::sin(theta) / (in.surfaces[0].mu_s * *r.N_s1 + in.surfaces[1].mu_s * *r.N_s2);
    EXPECT_NEAR(*r.Is1_raw, expected, 1e-8) << Replay(in);
    EXPECT_NEAR(*r.Is2_raw, expected, 1e-8);
  }
}

// I6: the arm presses on the same plane: μ = W sin θ/(W cos θ − F5).
TEST(Invariants, I6_ArmPressingOnThePlane) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    const Attitude a{Deg(20 * u(rng)), Deg(20 * u(rng))};
    if (Inclination(a) < Deg(1.5) || BlindMeasure(a) < 0.05) continue;
    SlipInput in = Plane(a, 0.9, kFourWheelCases[n % 4]);
    in.ee = {60.0 * u01(rng), 1 + n % 2};
    in.arm.theta1_rad = Deg(180 * u(rng));
    in.arm.d2_m = in.robot.arm_d2c_m;  // end effector in the contact plane
    const SlipResult r = EvaluateSlip(in);
    if (r.status == SlipStatus::kLiftOff) continue;  // the arm can lift a pair (then §8 applies)
    ASSERT_TRUE(r.ok()) << ToString(r.status) << " " << Replay(in);
    const double W = in.robot.weight_N, theta = Inclination(a);
    EXPECT_NEAR(*r.mu1, W * std::sin(theta) / (W * std::cos(theta) - in.ee.force_N), 1e-8) << Replay(in);
  }
}

// I7 and slip-model.md §12.1: pure roll at α = atan μs gives Isg = 0; 1° less > 0; 1° more = 0 with beyond_limit.
TEST(Invariants, I7_RollOracle) {
  const double mu_s = 0.522;
  const double alpha_lim = std::atan(mu_s);
  EXPECT_NEAR(alpha_lim, Deg(27.56), Deg(0.005));
  for (ContactCase cc : kFourWheelCases) {
    const SlipResult at = EvaluateSlip(Plane({alpha_lim, 0.0}, mu_s, cc));
    ASSERT_TRUE(at.ok());
    EXPECT_NEAR(*at.Isg, 0.0, 1e-12);
    EXPECT_NEAR(*at.mu1, mu_s, 1e-12);
    const SlipResult below = EvaluateSlip(Plane({alpha_lim - Deg(1), 0.0}, mu_s, cc));
    ASSERT_TRUE(below.ok());
    EXPECT_GT(*below.Isg, 0.02);
    EXPECT_FALSE(below.beyond_limit);
    const SlipResult above = EvaluateSlip(Plane({alpha_lim + Deg(1), 0.0}, mu_s, cc));
    ASSERT_TRUE(above.ok());
    EXPECT_EQ(*above.Isg, 0.0);
    EXPECT_TRUE(above.beyond_limit);
    EXPECT_LT(*above.Is1_raw, 0.0);
  }
}

// I8: level ground, or a step (both surfaces level, robot tilted), with F5 vertical: μ = 0, Is = 1.
TEST(Invariants, I8_LevelGroundAndSteps) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    SlipInput in;
    in.contact_case = kFourWheelCases[n % 4];
    in.surfaces = {Surface{{0, 0}, 0.5}, Surface{{0, 0}, 0.7}};
    in.robot_attitude = (n % 3 == 0) ? Attitude{0, 0} : Attitude{Deg(10 * u(rng)), Deg(10 * u(rng))};
    in.ee = {30.0 * u01(rng), 1 + n % 2};
    in.arm.theta1_rad = Deg(180 * u(rng));
    const SlipResult r = EvaluateSlip(in);
    if (r.status == SlipStatus::kLiftOff) continue;
    ASSERT_TRUE(r.ok()) << ToString(r.status) << " " << Replay(in);
    EXPECT_EQ(*r.mu1, 0.0) << Replay(in);
    EXPECT_EQ(*r.mu2, 0.0);
    EXPECT_EQ(*r.Isg, 1.0);
    EXPECT_FALSE(r.friction_reversed) << Replay(in);
    EXPECT_EQ(*r.delta_rule, n % 3 == 0 ? DeltaRule::kAllLevel : DeltaRule::kBothLevel);
  }
}

// I12: on the blind line tan φ = sin α the paper's sum is 0/0 (degenerate); combine = load gives tan θ.
TEST(Invariants, I12_BlindDirection) {
  for (double alpha_deg : {5.0, 12.0, 20.0, -15.0}) {
    const double alpha = Deg(alpha_deg);
    const double phi = std::atan(std::sin(alpha));
    const Attitude a{alpha, phi};
    EXPECT_LT(BlindMeasure(a), 1e-12);
    const SlipResult sum = EvaluateSlip(Plane(a, 0.8, ContactCase::kFront));
    EXPECT_EQ(sum.status, SlipStatus::kDegenerate) << alpha_deg;
    EXPECT_FALSE(sum.Isg.has_value());
    EXPECT_EQ(sum.SafeIsg(), 0.0);  // a planner reads it as unsafe
    const SlipResult load = EvaluateSlip(Plane(a, 0.8, ContactCase::kFront, CombineMode::kLoad));
    ASSERT_TRUE(load.ok());
    EXPECT_NEAR(*load.mu1, std::tan(Inclination(a)), 1e-9);
  }
}

// I18: Is in [0, 1]; Is_raw < 0 exactly when μ > μs; scaling both μs so that μ2 = μs2 gives
// Is1 = Is2 = 0 together (eq 35 is homogeneous in μs).
TEST(Invariants, I18_BoundsAndCommonLimit) {
  std::mt19937_64 rng(15);
  int checked = 0;
  for (int n = 0; n < 4000; ++n) {
    SlipInput in = testing::PlausibleRandom(rng, kFourWheelCases[n % 4]);
    const SlipResult r = EvaluateSlip(in);
    if (!r.ok()) continue;
    for (int s = 0; s < 2; ++s) {
      const double Is = s == 0 ? *r.Is1 : *r.Is2, raw = s == 0 ? *r.Is1_raw : *r.Is2_raw;
      const double mu = s == 0 ? *r.mu1 : *r.mu2, mu_s = in.surfaces[s].mu_s;
      EXPECT_GE(Is, 0.0);
      EXPECT_LE(Is, 1.0);
      if (std::abs(mu - mu_s) > 1e-9) {
        EXPECT_EQ(raw < 0.0, mu > mu_s) << Replay(in);
      }
    }
    if (*r.mu2 < 1e-3) continue;
    // Scale both μs by ρ = μ2/μs2: the same root solves the scaled equation, at the limit.
    const double rho = *r.mu2 / in.surfaces[1].mu_s;
    SlipInput lim = in;
    lim.surfaces[0].mu_s *= rho;
    lim.surfaces[1].mu_s *= rho;
    const SlipResult rl = EvaluateSlip(lim);
    if (!rl.ok()) continue;  // the limit denominator can vanish at the scaled μs
    EXPECT_NEAR(*rl.Is1_raw, 0.0, 1e-7) << Replay(lim);
    EXPECT_NEAR(*rl.Is2_raw, 0.0, 1e-7);
    ++checked;
  }
  EXPECT_GT(checked, 2000);
}

// I22: two wheels on a plane with the end effector on the same plane: μ = W sin θ/(W cos θ − F5), δ = ε.
TEST(Invariants, I22_TwoWheelsOnOnePlane) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int n = 0; n < 2000; ++n) {
    const Attitude a{Deg(20 * u(rng)), Deg(20 * u(rng))};
    if (Inclination(a) < Deg(0.5)) continue;
    SlipInput in;
    in.contact_case = ContactCase::kTwoWheel;
    in.surfaces = {Surface{a, 0.8}, Surface{a, 0.8}};
    in.robot_attitude = a;
    in.two_wheel = {static_cast<SupportPair>(n % 4), 1 + (n / 4) % 2};
    in.ee.surface = 1 + (n / 8) % 2;
    in.arm.d2_m = in.robot.arm_d2c_m;
    // Point the arm away from the support line so that it carries load.
    static constexpr double kTheta[] = {0.0, 180.0, 90.0, -90.0};  // rear, front, right, left support
    in.arm.theta1_rad = Deg(kTheta[n % 4] + 30 * u(rng));
    const SlipResult r = EvaluateSlip(in);
    if (r.status == SlipStatus::kEeTension || r.status == SlipStatus::kLiftOff) continue;
    ASSERT_TRUE(r.ok()) << ToString(r.status) << " " << Replay(in);
    const double W = in.robot.weight_N, theta = Inclination(a), F5 = *r.F5_N;
    const double mu = in.two_wheel.surface == 1 ? *r.mu1 : *r.mu2;
    const double delta = in.two_wheel.surface == 1 ? *r.delta1_rad : *r.delta2_rad;
    EXPECT_NEAR(mu, W * std::sin(theta) / (W * std::cos(theta) - F5), 1e-9) << Replay(in);
    EXPECT_NEAR(Wrap(delta - RiseLine(a)), 0.0, 1e-9) << Replay(in);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace slipnav::slip
