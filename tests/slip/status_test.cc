// Every status of slip-model.md §7.9 and §8.4, each on a configuration that produces it, with the failing
// condition re-derived independently (world-frame rotations, not the library's process variables),
// and the §7.9 rule that a failure leaves every index field undefined.

#include <gtest/gtest.h>

#include "slipnav/slip/io/score_json.h"
#include "slipnav/slip/slip_index.h"
#include "test_util.h"

namespace slipnav::slip {
namespace {

using testing::Deg;
using testing::RotationAA;

SlipInput FromJson(const char* text) {
  const io::ParsedConfig p = io::ParseConfig(text);
  EXPECT_TRUE(p.problems.empty()) << text;
  return p.input;
}

void ExpectUndefinedIndices(const SlipResult& r) {
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.friction_reversed);
  EXPECT_FALSE(r.beyond_limit);
  for (const auto* f : {&r.mu1, &r.mu2, &r.N_s1, &r.N_s2, &r.N_s1_lim, &r.N_s2_lim, &r.Is1_raw, &r.Is2_raw, &r.Is1,
                        &r.Is2, &r.Isg})
    EXPECT_FALSE(f->has_value());
  EXPECT_EQ(r.SafeIsg(), 0.0);  // a planner reads every failure as unsafe
}

// e = Zc-component of the friction direction, f = of the normal, for surface s and direction δ.
std::pair<double, double> Couplings(const SlipInput& in, int s, double delta) {
  const Eigen::Matrix3d Q = RotationAA(in.robot_attitude).transpose() * RotationAA(in.surfaces[s - 1].attitude);
  return {(Q * Eigen::Vector3d(std::cos(delta), std::sin(delta), 0)).z(), Q(2, 2)};
}

TEST(Status, LiftOffFourWheels) {
  // A large end-effector force ahead of the front pair unloads it (the S2 pair of a front crossing).
  SlipInput in;
  in.surfaces = {Surface{{0, Deg(5)}, 0.6}, Surface{{0, Deg(-5)}, 0.6}};
  in.ee = {600.0, 1};
  in.arm = {0.0, in.robot.arm_d2c_m};
  const SlipResult r = EvaluateSlip(in);
  EXPECT_EQ(r.status, SlipStatus::kLiftOff);
  ExpectUndefinedIndices(r);
  ASSERT_TRUE(r.four_wheel.has_value());
  EXPECT_TRUE(r.four_wheel->lift_s2_pair);
  EXPECT_FALSE(r.four_wheel->lift_s1_pair);
  EXPECT_FALSE(r.four_wheel->process.has_value());  // not computed for lift_off (§9.3)
  // Independently: the moment of gravity and F5 about the rear contact line, in W, needs a
  // pulling (negative) normal load on the front line.
  const Eigen::Matrix3d Rc = RotationAA(in.robot_attitude);
  const double dxr = in.robot.wheel_radius_m * std::sin(-in.surfaces[0].attitude.pitch_rad);
  const double dxf = in.robot.wheel_radius_m * std::sin(-in.surfaces[1].attitude.pitch_rad);
  const Eigen::Vector3d B = Rc * Eigen::Vector3d(-in.robot.x_rear_m + dxr, 0, 0);
  const Eigen::Vector3d A = Rc * Eigen::Vector3d(in.robot.x_front_m + dxf, 0, 0);
  const Eigen::Vector3d G(0, 0, -in.robot.weight_N);
  const Eigen::Vector3d F5 = 600.0 * RotationAA(in.surfaces[0].attitude).col(2);
  const Eigen::Vector3d axis = Rc.col(1);
  const double M_ext = ((Rc * testing::CogC(in) - B).cross(G) + (Rc * testing::EeC(in) - B).cross(F5)).dot(axis);
  // A unit upward (Zc) load L on the front line gives the moment L·((A − B) × Zc)·axis.
  const double per_unit = (A - B).cross(Rc.col(2)).dot(axis);
  EXPECT_LT(-M_ext / per_unit, 0.0);
}

TEST(Status, DegenerateOnTheBlindLine) {
  const double alpha = Deg(15), phi = std::atan(std::sin(alpha));
  const SlipResult r = EvaluateSlip(MakeSingleSurfaceInput(Surface{{alpha, phi}, 0.7}));
  EXPECT_EQ(r.status, SlipStatus::kDegenerate);
  ExpectUndefinedIndices(r);
  EXPECT_EQ(r.four_wheel->quadratic->kind, QuadraticDiagnostics::Kind::kDegenerate);
  EXPECT_TRUE(r.delta1_rad.has_value());  // δ of step 2 are still reported
}

TEST(Status, NoRealRoot) {
  std::mt19937_64 rng(51);
  int found = 0;
  for (int n = 0; n < 4000 && found < 20; ++n) {
    const SlipInput in = testing::PlausibleRandom(rng, static_cast<ContactCase>(n % 4));
    const SlipResult r = EvaluateSlip(in);
    if (r.status != SlipStatus::kNoRealRoot) continue;
    ++found;
    ExpectUndefinedIndices(r);
    const auto& q = *r.four_wheel->quadratic;
    EXPECT_EQ(q.kind, QuadraticDiagnostics::Kind::kComplex);
    EXPECT_LT(q.B * q.B - 4 * q.A * q.C, 0.0);
    EXPECT_EQ(q.root_count, 0);
  }
  EXPECT_GE(found, 20);
}

// Found by a random search over wide configurations (|angles| ≤ 60°, μs up to 10).
constexpr const char* kNoAdmissible[] = {
    R"({"case":"left","s1":{"roll_deg":-47.15354021514384,"pitch_deg":-58.2939840754967,"mu_s":0.8739871218830355},"s2":{"roll_deg":-48.293555345464384,"pitch_deg":41.605542729023114,"mu_s":0.7100097820686535},"robot_pose":{"roll_deg":25.15383743181891,"pitch_deg":26.064848686585485},"arm":{"theta1_deg":-157.86513970968937,"d2":-282.5},"ee":{"Fs":57.68667029417942,"surface":2}})",
    R"({"case":"lateral","s1":{"roll_deg":-34.591938908363204,"pitch_deg":-37.7395023366411,"mu_s":0.685711440864583},"s2":{"roll_deg":2.1665000075509377,"pitch_deg":58.49631325955764,"mu_s":1.0652689838798977},"robot_pose":{"roll_deg":-32.970775264485084,"pitch_deg":-25.385236853900825},"arm":{"theta1_deg":-94.80603967868261,"d2":-282.5},"ee":{"Fs":45.70447132493431,"surface":2}})",
    R"({"case":"front","s1":{"roll_deg":-53.67137383681428,"pitch_deg":-56.396777511127674,"mu_s":9.866537655481544},"s2":{"roll_deg":-0.22402141008993626,"pitch_deg":8.722562146286613,"mu_s":3.214585764749221},"robot_pose":{"roll_deg":13.845418122966242,"pitch_deg":27.56781389068508},"arm":{"theta1_deg":173.11694338737414,"d2":-282.5},"ee":{"Fs":8.815694793758496,"surface":1}})",
};

TEST(Status, NoAdmissibleRoot) {
  for (const char* text : kNoAdmissible) {
    const SlipInput in = FromJson(text);
    const SlipResult r = EvaluateSlip(in);
    ASSERT_EQ(r.status, SlipStatus::kNoAdmissibleRoot) << text;
    ExpectUndefinedIndices(r);
    const auto& q = *r.four_wheel->quadratic;
    ASSERT_GT(q.root_count, 0);
    EXPECT_EQ(q.admissible_count, 0);
    // Each real root makes a normal sum non-positive with the rule δ (recomputed couplings).
    const auto [e, f] = Couplings(in, 2, *r.delta2_rad);
    const auto [k, l] = Couplings(in, 1, *r.delta1_rad);
    const double kappa = in.surfaces[0].mu_s / in.surfaces[1].mu_s;
    for (int i = 0; i < q.root_count; ++i) {
      const double mu2 = q.roots[i];
      EXPECT_TRUE(mu2 * e + f <= 1e-12 || kappa * mu2 * k + l <= 1e-12) << text;
    }
  }
}

constexpr const char* kLimitInvalid[] = {
    R"({"case":"lateral","s1":{"roll_deg":-40.636350651173714,"pitch_deg":-20.577271405430587,"mu_s":0.36986481842745655},"s2":{"roll_deg":40.48537543489451,"pitch_deg":9.866383031095793,"mu_s":1.1278500411803567},"robot_pose":{"roll_deg":29.35069215538533,"pitch_deg":11.627068490907204},"arm":{"theta1_deg":176.76479205193462,"d2":-282.5},"ee":{"Fs":31.70060688070782,"surface":2}})",
    R"({"case":"left","s1":{"roll_deg":36.70298804313173,"pitch_deg":7.28559050772295,"mu_s":0.7943322527186878},"s2":{"roll_deg":-42.87793098680354,"pitch_deg":-7.452401615531444,"mu_s":1.1166779778413727},"robot_pose":{"roll_deg":-26.34687000823492,"pitch_deg":-15.124649545726909},"arm":{"theta1_deg":-176.46445700054804,"d2":-282.5},"ee":{"Fs":47.43425364338328,"surface":2}})",
    R"({"case":"front","s1":{"roll_deg":26.944098571037078,"pitch_deg":-14.024820782887012,"mu_s":2.7928728170821673},"s2":{"roll_deg":-15.70550098436792,"pitch_deg":-22.740310776238314,"mu_s":7.915722445798782},"robot_pose":{"roll_deg":28.735821021418932,"pitch_deg":-4.199163146216942},"arm":{"theta1_deg":33.662541070243755,"d2":-282.5},"ee":{"Fs":21.98623209781794,"surface":1}})",
};

TEST(Status, LimitInvalid) {
  for (const char* text : kLimitInvalid) {
    const SlipInput in = FromJson(text);
    const SlipResult r = EvaluateSlip(in);
    ASSERT_EQ(r.status, SlipStatus::kLimitInvalid) << text;
    ExpectUndefinedIndices(r);
    // The failure reports the rule δ (before reversal); the limit uses the final δ.
    const double turn = *r.four_wheel->quadratic->chosen < 0 ? kPi : 0.0;
    const auto [e, f] = Couplings(in, 2, *r.delta2_rad + turn);
    const auto [k, l] = Couplings(in, 1, *r.delta1_rad + turn);
    EXPECT_TRUE(in.surfaces[1].mu_s * e + f <= 1e-12 || in.surfaces[0].mu_s * k + l <= 1e-12) << text;
  }
}

SlipInput TwoWheel(SupportPair pair, double theta1_deg) {
  SlipInput in;
  in.contact_case = ContactCase::kTwoWheel;
  in.surfaces = {Surface{{Deg(3), Deg(4)}, 0.6}, Surface{{Deg(-5), Deg(2)}, 0.6}};
  in.robot_attitude = {Deg(3), Deg(4)};
  in.two_wheel = {pair, 1};
  in.ee.surface = 1;
  in.arm = {Deg(theta1_deg), in.robot.arm_d2c_m};
  return in;
}

TEST(Status, TwoWheelEndEffectorTension) {
  // The arm points backwards behind the rear support line: it would have to pull.
  const SlipResult r = EvaluateSlip(TwoWheel(SupportPair::kRear, 180.0));
  EXPECT_EQ(r.status, SlipStatus::kEeTension);
  ExpectUndefinedIndices(r);
  ASSERT_TRUE(r.F5_N.has_value());
  EXPECT_LT(*r.F5_N, 0.0);
  EXPECT_TRUE(r.F5_C.has_value());
  EXPECT_FALSE(r.delta1_rad.has_value());
}

TEST(Status, TwoWheelDegenerate) {
  // End effector exactly over the support line (x_r + a1 cos θ1 = 0), in the contact plane, on a
  // surface parallel to the robot: the moment arm of F5 vanishes.
  SlipInput in = TwoWheel(SupportPair::kRear, 0.0);
  in.robot_attitude = in.surfaces[0].attitude;
  in.arm.theta1_rad = std::acos(-in.robot.x_rear_m / in.robot.arm_a1_m);
  const SlipResult r = EvaluateSlip(in);
  EXPECT_EQ(r.status, SlipStatus::kDegenerate);
  ExpectUndefinedIndices(r);
  EXPECT_FALSE(r.F5_N.has_value());
}

TEST(Status, TwoWheelLiftOff) {
  // End effector 2 mm in front of the rear support line: F5 must be huge and the pair would pull.
  SlipInput in = TwoWheel(SupportPair::kRear, 0.0);
  in.robot_attitude = in.surfaces[0].attitude;
  in.arm.theta1_rad = std::acos((-in.robot.x_rear_m + 0.002) / in.robot.arm_a1_m);
  const SlipResult r = EvaluateSlip(in);
  EXPECT_EQ(r.status, SlipStatus::kLiftOff);
  ExpectUndefinedIndices(r);
  ASSERT_TRUE(r.F5_N.has_value());
  EXPECT_GT(*r.F5_N, in.robot.weight_N);
  ASSERT_TRUE(r.two_wheel->F_pair_S.has_value());
  EXPECT_LE(r.two_wheel->F_pair_S->z(), 0.0);
}

TEST(Status, InvalidInputCollectsEveryProblem) {
  SlipInput in;
  in.robot.weight_N = -1.0;
  in.surfaces[0].mu_s = 0.0;
  in.surfaces[1].attitude.roll_rad = Deg(90);
  in.robot_attitude.pitch_rad = std::nan("");
  in.ee.force_N = -3.0;
  in.ee.surface = 3;
  const SlipResult r = EvaluateSlip(in);
  EXPECT_EQ(r.status, SlipStatus::kInvalidInput);
  ExpectUndefinedIndices(r);
  ASSERT_EQ(r.problems.size(), 6u);
  for (const char* field : {"weight_N", "s1.mu_s", "s2.roll", "robot_pose.pitch", "ee.force_N", "ee.surface"}) {
    bool named = false;
    for (const auto& p : r.problems) named |= p.find(field) != std::string::npos;
    EXPECT_TRUE(named) << field;
  }
  EXPECT_FALSE(r.four_wheel.has_value());
}

TEST(Status, RobotWithoutArm) {
  SlipInput in;
  in.robot.has_arm = false;
  in.robot.cog.kr_m = 0.0;
  in.robot.cog.kc = 0.0;
  in.surfaces = {Surface{{Deg(5), 0}, 0.6}, Surface{{Deg(8), 0}, 0.6}};
  in.robot_attitude = {Deg(6), 0};
  EXPECT_TRUE(EvaluateSlip(in).ok());
  in.ee.force_N = 10.0;
  EXPECT_EQ(EvaluateSlip(in).status, SlipStatus::kInvalidInput);
  in.ee.force_N = 0.0;
  in.contact_case = ContactCase::kTwoWheel;
  EXPECT_EQ(EvaluateSlip(in).status, SlipStatus::kInvalidInput);
}

// The evaluator with hoisted surface work gives exactly what the one-shot entry point gives.
TEST(Evaluator, HoistedEqualsOneShot) {
  std::mt19937_64 rng(52);
  for (int n = 0; n < 2000; ++n) {
    const SlipInput in = testing::PlausibleRandom(rng, static_cast<ContactCase>(n % 4));
    const SlipEvaluator ev(in), lean(in, /*diagnostics=*/false);
    SlipResult out, lean_out;
    for (int k = 0; k < 3; ++k) {
      SlipInput moved = in;
      moved.robot_attitude.roll_rad += Deg(k);
      const SlipState state{moved.robot_attitude, moved.arm, moved.ee.force_N};
      ev.Evaluate(state, &out);  // reused *out
      lean.Evaluate(state, &lean_out);
      const SlipResult ref = EvaluateSlip(moved);
      ASSERT_EQ(out.status, ref.status);
      ASSERT_EQ(lean_out.status, ref.status);
      ASSERT_EQ(out.Isg.has_value(), ref.Isg.has_value());
      if (ref.Isg) {
        EXPECT_EQ(*out.Isg, *ref.Isg);
        EXPECT_EQ(*lean_out.Isg, *ref.Isg);
        EXPECT_EQ(*lean_out.mu1, *ref.mu1);
        EXPECT_EQ(*lean_out.delta2_rad, *ref.delta2_rad);
      }
      EXPECT_EQ(out.friction_reversed, ref.friction_reversed);
      EXPECT_EQ(lean_out.friction_reversed, ref.friction_reversed);
      EXPECT_TRUE(out.four_wheel.has_value());
      EXPECT_FALSE(lean_out.four_wheel.has_value());
    }
  }
}

}  // namespace
}  // namespace slipnav::slip
