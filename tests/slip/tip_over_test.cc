// The force-angle tip-over margin against closed forms (a box on a side slope and on a pitch, a
// load beyond an axle) and against the contact-set margin: a rigid body on coplanar supports with
// ample friction stands (an equilibrium with compressive contact forces exists) exactly where the
// force angle is positive.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "slipnav/slip/contact_margin.h"
#include "slipnav/slip/tip_over.h"

namespace slipnav::slip {
namespace {

using Eigen::Vector3d;

// Four supports of a box, half-length x, half-width t, at z = 0; its CoG at height h on the axis.
TipOverInput Box(double x, double t, double h, const Vector3d& force) {
  TipOverInput in;
  in.support_m = {{x, t, 0}, {x, -t, 0}, {-x, t, 0}, {-x, -t, 0}};
  in.cog_m = {0, 0, h};
  in.force_N = force;
  return in;
}

// On a plane rolled by α (left side up) the weight in the body frame leans to the right (−y), and
// the body tips about its right edge when tan α = t / h.
TEST(TipOver, BoxOnASideSlopeIsTheClosedForm) {
  const double x = 0.3, t = 0.2, h = 0.25, W = 100.0;
  for (const double alpha_deg : {0.0, 10.0, 30.0, 38.0, 39.0, 45.0}) {
    SCOPED_TRACE(alpha_deg);
    const double a = DegToRad(alpha_deg);
    const TipOverResult r = EvaluateTipOver(Box(x, t, h, W * Vector3d(0, -std::sin(a), -std::cos(a))));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(r.angle_rad, std::atan(t / h) - a, 1e-12);
    // The critical axis is the right edge, supports 1 and 3 (y = −t).
    EXPECT_EQ(std::min(r.axis[0], r.axis[1]), 1);
    EXPECT_EQ(std::max(r.axis[0], r.axis[1]), 3);
    EXPECT_EQ(r.axis_angle_rad.size(), 4u);
  }
  // Mirrored: rolled the other way, the left edge.
  const double a = DegToRad(20.0);
  const TipOverResult l = EvaluateTipOver(Box(x, t, h, W * Vector3d(0, std::sin(a), -std::cos(a))));
  EXPECT_NEAR(l.angle_rad, std::atan(t / h) - a, 1e-12);
  EXPECT_EQ(std::min(l.axis[0], l.axis[1]), 0);
  EXPECT_EQ(std::max(l.axis[0], l.axis[1]), 2);
}

TEST(TipOver, BoxOnAPitchTipsAboutTheFrontAxle) {
  const double x = 0.3, t = 0.2, h = 0.25, W = 100.0;
  const double phi = DegToRad(25.0);  // nose down: the weight leans forward (+x)
  const TipOverResult r = EvaluateTipOver(Box(x, t, h, W * Vector3d(std::sin(phi), 0, -std::cos(phi))));
  EXPECT_NEAR(r.angle_rad, std::atan(x / h) - phi, 1e-12);
  EXPECT_EQ(std::min(r.axis[0], r.axis[1]), 0);
  EXPECT_EQ(std::max(r.axis[0], r.axis[1]), 1);
}

// A vertical load P at a point beyond the front axle (x_e > x) tips the body where the moment
// about the axle balances: P (x_e − x) = W x. The couple form of T2 crosses zero there.
TEST(TipOver, ALoadBeyondTheAxleTipsWhereTheMomentsBalance) {
  const double x = 0.3, t = 0.2, h = 0.25, W = 100.0, x_e = 0.6;
  const double P_tip = W * x / (x_e - x);
  for (const double P : {0.0, 0.5 * P_tip, 0.99 * P_tip, 1.01 * P_tip, 2.0 * P_tip}) {
    SCOPED_TRACE(P);
    TipOverInput in = Box(x, t, h, Vector3d(0, 0, -W - P));
    in.moment_Nm = (Vector3d(x_e, 0, 0.1) - in.cog_m).cross(Vector3d(0, 0, -P));
    const TipOverResult r = EvaluateTipOver(in);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.angle_rad > 0.0, P < P_tip);
    if (P > 0.9 * P_tip) {
      EXPECT_EQ(std::min(r.axis[0], r.axis[1]), 0);
      EXPECT_EQ(std::max(r.axis[0], r.axis[1]), 1);
    }
  }
}

// Random bodies on three to six coplanar supports, random CoGs and loads: with friction ample
// enough to hold any tangential load, the contact-set margin finds compressive forces that balance
// the load exactly where the force angle says the body stands.
TEST(TipOver, StandsExactlyWhereTheContactSetMarginFindsAnEquilibrium) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int standing = 0, tipping = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + trial % 4;
    TipOverInput tip;
    ContactMarginInput cm;
    for (int i = 0; i < n; ++i) {
      const Vector3d p(0.4 * u(rng), 0.3 * u(rng), 0.0);
      tip.support_m.push_back(p);
      PointContact c;
      c.point_m = p;
      c.normal = Vector3d::UnitZ();
      c.mu_s = 50.0;
      cm.contacts.push_back(c);
    }
    tip.cog_m = Vector3d(0.15 * u(rng), 0.1 * u(rng), 0.1 + 0.2 * std::abs(u(rng)));
    const double lean = 0.6 * std::abs(u(rng)), dir = 3.2 * u(rng);
    tip.force_N = 100.0 * Vector3d(std::sin(lean) * std::cos(dir), std::sin(lean) * std::sin(dir), -std::cos(lean));
    cm.force_N = tip.force_N;
    cm.moment_Nm = tip.cog_m.cross(tip.force_N);
    const TipOverResult r = EvaluateTipOver(tip);
    ASSERT_TRUE(r.ok());
    if (std::abs(r.angle_rad) < 1e-3) continue;  // on the edge: either answer is right
    ContactMarginOptions o;
    o.normal_cap = 1000.0;
    const ContactMarginResult m = EvaluateContactMargin(cm, o);
    ASSERT_NE(m.status, ContactMarginStatus::kInvalidInput) << m.message;
    EXPECT_EQ(r.angle_rad > 0.0, m.ok()) << "trial " << trial << ": angle " << r.angle_rad << ", " << m.message;
    (r.angle_rad > 0.0 ? standing : tipping)++;
  }
  EXPECT_GT(standing, 50);  // both kinds occur
  EXPECT_GT(tipping, 50);
}

// The robot on a side slope: its CoG (eq 4) gives the closed form atan((y_t/2 − y_g)/z_g) − α for
// the right side, and the margin is 1 on level ground and 0 at the onset.
TEST(TipOver, RobotOnASideSlopeAndItsMargin) {
  RobotContactState st;
  st.robot = LazaroRobot();
  st.arm.theta1_rad = DegToRad(-90.0);  // the arm swung to the right: the CoG moves right
  const RobotModel& r = st.robot;
  const double yg = r.cog.kb_m + r.cog.kr_m * std::sin(st.arm.theta1_rad);
  const double zg = r.cog.kc * r.arm_d2c_m + r.cog.kd_m;
  const double alpha_tip = std::atan((0.5 * r.track_m + yg) / zg);  // yg < 0: closer to the right edge
  for (const double frac : {0.0, 0.5, 1.0, 1.05}) {
    SCOPED_TRACE(frac);
    const double a = frac * alpha_tip;
    st.robot_attitude = {a, 0.0};
    for (auto& w : st.wheel_surface) w = Surface{{a, 0.0}, 1.0};
    const RobotTipOver t = EvaluateRobotTipOver(st);
    ASSERT_TRUE(t.result.ok()) << t.result.message;
    EXPECT_NEAR(t.result.angle_rad, alpha_tip - a, 1e-9);
    EXPECT_NEAR(t.level_angle_rad, alpha_tip, 1e-9);
    EXPECT_NEAR(t.margin, 1.0 - frac, 1e-9);
  }
}

TEST(TipOver, ManySupportsOnARegularPolygon) {
  // 12 supports on a regular dodecagon of circumradius R, 8 more inside it, the CoG at height h on
  // the axis, gravity down: every edge is an axis at the apothem a = R cos(π/12), θ = atan(a / h).
  const double R = 0.5, h = 0.4;
  TipOverInput in;
  for (int k = 0; k < 12; ++k) in.support_m.emplace_back(R * std::cos(k * kPi / 6), R * std::sin(k * kPi / 6), 0.0);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int k = 0; k < 8; ++k) in.support_m.emplace_back(u(rng), u(rng), 0.0);
  in.cog_m = {0, 0, h};
  in.force_N = {0, 0, -100};
  const TipOverResult r = EvaluateTipOver(in);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.axis_angle_rad.size(), 12u);
  for (const double theta : r.axis_angle_rad) EXPECT_NEAR(theta, std::atan(R * std::cos(kPi / 12) / h), 1e-12);
  EXPECT_LT(r.axis[0], 12);
  EXPECT_LT(r.axis[1], 12);
}

TEST(TipOver, TheRobotsMarginIsTheForceAngleOfItsContacts) {
  // Random robot states (attitudes, surfaces per wheel, lifted wheels, the arm, the end effector
  // pressing or in contact): the robot's margin is, bit for bit, EvaluateTipOver() of the contact
  // set's points (RobotContacts) with the CoG of eq 4 and the load reduced to it.
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> ang(-0.5, 0.5), th(-kPi, kPi), unit(0.0, 1.0);
  int lifted = 0, pressing = 0, contact = 0;
  for (int k = 0; k < 3000; ++k) {
    RobotContactState st;
    st.robot = LazaroRobot();
    st.robot_attitude = {ang(rng), ang(rng)};
    st.arm.theta1_rad = th(rng);
    if (unit(rng) < 0.5) st.arm.d2_m = st.robot.arm_d2c_m + 0.1 * ang(rng);
    for (auto& w : st.wheel_surface) w = Surface{{ang(rng), ang(rng)}, 0.3 + unit(rng)};
    if (unit(rng) < 0.3) st.wheel_surface[static_cast<int>(4 * unit(rng)) % 4].reset(), ++lifted;
    const double e = unit(rng);
    st.ee = e < 0.4 ? RobotContactState::EndEffector::kNone
            : e < 0.7 ? RobotContactState::EndEffector::kPressing : RobotContactState::EndEffector::kContact;
    pressing += st.ee == RobotContactState::EndEffector::kPressing;
    contact += st.ee == RobotContactState::EndEffector::kContact;
    st.ee_surface = Surface{{ang(rng), ang(rng)}, 0.0};
    st.ee_force_N = 50.0 * unit(rng);

    const ContactMarginInput c = RobotContacts(st);
    TipOverInput in;
    for (const PointContact& pc : c.contacts) in.support_m.push_back(pc.point_m);
    const CogConstants& g = st.robot.cog;
    const double d2 = st.arm.d2_m.value_or(st.robot.arm_d2c_m);
    in.cog_m = {g.ka_m + g.kr_m * std::cos(st.arm.theta1_rad), g.kb_m + g.kr_m * std::sin(st.arm.theta1_rad),
                g.kc * d2 + g.kd_m};  // eq 4
    in.force_N = c.force_N;
    in.moment_Nm = c.moment_Nm - in.cog_m.cross(c.force_N);
    const TipOverResult expected = EvaluateTipOver(in);
    const RobotTipOver got = EvaluateRobotTipOver(st, 1.0);
    ASSERT_EQ(got.result.ok(), expected.ok()) << k;
    ASSERT_EQ(got.result.angle_rad, expected.angle_rad) << k;
    ASSERT_EQ(got.result.beta_Nm, expected.beta_Nm) << k;
    ASSERT_EQ(got.result.axis, expected.axis) << k;
    ASSERT_EQ(got.result.axis_angle_rad, expected.axis_angle_rad) << k;
  }
  EXPECT_GT(lifted, 500);
  EXPECT_GT(pressing, 500);
  EXPECT_GT(contact, 500);
}

TEST(TipOver, TwoSupportsAndBadInput) {
  TipOverInput in;
  in.support_m = {{0, 0.2, 0}, {0, -0.2, 0}};
  in.cog_m = {0, 0, 0.3};
  in.force_N = {0, 0, -10};
  TipOverResult r = EvaluateTipOver(in);  // balanced on a line: neutral about it, tips sideways at once
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.angle_rad, 0.0, 1e-12);
  in.force_N = {0.1, 0, -10};
  EXPECT_LT(EvaluateTipOver(in).angle_rad, 0.0);
  in.support_m.pop_back();
  EXPECT_EQ(EvaluateTipOver(in).status, TipOverStatus::kInvalidInput);
  in.support_m = {{0, 0.2, 0}, {0, -0.2, std::nan("")}};
  EXPECT_NE(EvaluateTipOver(in).message.find("support 1"), std::string::npos);
  in.support_m = {{0, 0.2, 0}, {0, -0.2, 0}};
  in.force_N = Vector3d::Zero();
  EXPECT_EQ(EvaluateTipOver(in).status, TipOverStatus::kInvalidInput);
}

// T4 of docs/tip-over.md: with the four wheels on one plane of inclination θ and the arm as on the
// level, every axis's force angle is its level value less at most θ, so that the margin is at least
// 1 − θ/θ_level; tilted straight towards the level's critical axis, exactly that.
TEST(TipOver, OnOnePlaneTheMarginIsAtLeastOneLessTheInclinationOverTheLevelAngle) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RobotModel tall = LazaroRobot();
  tall.cog.kd_m = 0.35;
  int tested = 0;
  for (const RobotModel& robot : {LazaroRobot(), tall}) {
    for (int n = 0; n < 400; ++n) {
      RobotContactState st;
      st.robot = robot;
      st.arm.theta1_rad = n % 3 == 0 ? 0.0 : DegToRad(180.0 * u(rng));
      const double level = LevelTipAngle(robot, st.arm);
      ASSERT_GT(level, 0.0);
      const double tilt = DegToRad(35.0 * std::abs(u(rng)));
      // Four planes tilted straight along ±x and ±y, then one at random.
      const Attitude straight[4] = {{tilt, 0.0}, {-tilt, 0.0}, {0.0, tilt}, {0.0, -tilt}};
      double tightest = 1.0;
      for (int k = 0; k < 5; ++k) {
        const Attitude a = k < 4 ? straight[k] : Attitude{DegToRad(30.0 * u(rng)), DegToRad(30.0 * u(rng))};
        st.robot_attitude = a;
        for (auto& w : st.wheel_surface) w = Surface{a, 1.0};
        const RobotTipOver t = EvaluateRobotTipOver(st, level);
        ASSERT_TRUE(t.result.ok()) << t.result.message;
        const double bound = 1.0 - Inclination(a) / level;
        EXPECT_GE(t.margin, bound - 1e-12) << "roll " << a.roll_rad << " pitch " << a.pitch_rad;
        if (k < 4) tightest = std::min(tightest, t.margin - bound);
        ++tested;
      }
      // Towards the critical axis the bound is the margin while that axis stays the critical one.
      if (tilt < 0.5 * level) EXPECT_LT(tightest, 1e-9) << "tilt " << tilt;
    }
  }
  EXPECT_EQ(tested, 4000);
}

}  // namespace
}  // namespace slipnav::slip
