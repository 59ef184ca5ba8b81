// Frames and angles (slip-model.md §1, §2) and the exact projections I1–I3 (slip-model.md §11).

#include <gtest/gtest.h>

#include <random>

#include "slipnav/slip/conventions.h"
#include "slipnav/slip/slip_index.h"
#include "test_util.h"

namespace slipnav::slip {
namespace {

using testing::Deg;
using testing::RotationAA;

TEST(Conventions, AttitudeMatrixIsPitchAfterRoll) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Attitude a{u(rng), u(rng)};
    EXPECT_LT((AttitudeMatrix(a) - RotationAA(a)).norm(), 1e-14);
    EXPECT_LT((NormalInWorld(a) - RotationAA(a).col(2)).norm(), 1e-14);
  }
}

TEST(Conventions, SignsOfRollAndPitch) {
  // φ > 0: nose down (the X axis has a negative global z); α > 0: left side up.
  EXPECT_LT(AttitudeMatrix({0.0, Deg(10)}).col(0).z(), 0.0);
  EXPECT_GT(AttitudeMatrix({Deg(10), 0.0}).col(1).z(), 0.0);
}

TEST(Conventions, AttitudeFromNormalInvertsNormal) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Attitude a{u(rng), u(rng)};
    const Attitude b = AttitudeFromNormal(3.0 * NormalInWorld(a));
    EXPECT_NEAR(a.roll_rad, b.roll_rad, 1e-12);
    EXPECT_NEAR(a.pitch_rad, b.pitch_rad, 1e-12);
  }
}

TEST(Conventions, HeightOfPlaneMatchesSlopes) {
  // §2.3: z = −(n_x x + n_y y)/n_z, dz/dx = −tan φ, dz/dy = tan α / cos φ.
  const Attitude a{Deg(12), Deg(-7)};
  const Eigen::Vector3d n = NormalInWorld(a);
  EXPECT_NEAR(-n.x() / n.z(), -std::tan(a.pitch_rad), 1e-14);
  EXPECT_NEAR(-n.y() / n.z(), std::tan(a.roll_rad) / std::cos(a.pitch_rad), 1e-14);
}

TEST(Conventions, InclinationIsAngleToVertical) {
  const Attitude a{Deg(20), Deg(30)};
  EXPECT_NEAR(Inclination(a), std::acos(NormalInWorld(a).z()), 1e-14);
  EXPECT_EQ(Inclination({0.0, 0.0}), 0.0);
}

TEST(Conventions, WrapFollowsSpec) {
  EXPECT_DOUBLE_EQ(Wrap(kPi), kPi);
  EXPECT_DOUBLE_EQ(Wrap(-kPi), kPi);  // both ±π report as 180°
  EXPECT_NEAR(Wrap(3 * kPi), kPi, 1e-15);
  EXPECT_NEAR(Wrap(Deg(190)), Deg(-170), 1e-14);
  EXPECT_NEAR(Wrap(Deg(-190)), Deg(170), 1e-14);
  EXPECT_DOUBLE_EQ(Wrap(0.5), 0.5);
}

// I1: the expanded eqs 8–13 of §4.2 equal Qs·(μ cδ, μ sδ, 1)·N computed with the library's R.
TEST(Invariants, I1_ExpandedProjectionsEqualMatrixProduct) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int n = 0; n < 2000; ++n) {
    const double ac = u(rng), pc = u(rng), as = u(rng), ps = u(rng), dl = 2 * u(rng);
    const double sac = std::sin(ac), cac = std::cos(ac), spc = std::sin(pc), cpc = std::cos(pc);
    const double sas = std::sin(as), cas = std::cos(as), sps = std::sin(ps), cps = std::cos(ps);
    const double sd = std::sin(dl), cd = std::cos(dl);
    // §4.2 written out (eq 25 form).
    const double a = cpc * cps * cd + cpc * sps * sas * sd + spc * sps * cd - spc * cps * sas * sd;
    const double b = cpc * sps * cas - spc * cps * cas;
    const double c = spc * sac * cps * cd + spc * sac * sps * sas * sd + cac * cas * sd - cpc * sac * sps * cd +
                     cpc * sac * cps * sas * sd;
    const double d = spc * sac * sps * cas - cac * sas + cpc * sac * cps * cas;
    const double e = spc * cac * cps * cd + spc * cac * sps * sas * sd - sac * cas * sd - cpc * cac * sps * cd +
                     cpc * cac * cps * sas * sd;
    const double f = spc * cac * sps * cas + sac * sas + cpc * cac * cps * cas;
    const Eigen::Matrix3d Q = RotationAA({ac, pc}).transpose() * RotationAA({as, ps});
    const Eigen::Vector3d t = Q * Eigen::Vector3d(cd, sd, 0), nrm = Q * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR(a, t.x(), 1e-12);
    EXPECT_NEAR(c, t.y(), 1e-12);
    EXPECT_NEAR(e, t.z(), 1e-12);
    EXPECT_NEAR(b, nrm.x(), 1e-12);
    EXPECT_NEAR(d, nrm.y(), 1e-12);
    EXPECT_NEAR(f, nrm.z(), 1e-12);
    EXPECT_NEAR(b, cas * std::sin(ps - pc), 1e-12);
    // eqs 11–13: F5 components, against the library's end-effector force in a four-wheel case.
    SlipInput in;
    in.robot_attitude = {ac, pc};
    in.surfaces = {Surface{{as, ps}, 0.5}, Surface{{0.1, 0.1}, 0.5}};
    in.ee = {20.0, 1};
    const SlipResult r = EvaluateSlip(in);
    ASSERT_TRUE(r.F5_C.has_value());
    EXPECT_NEAR(r.F5_C->x(), 20.0 * (cpc * sps * cas - spc * cps * cas), 1e-11);
    EXPECT_NEAR(r.F5_C->y(), 20.0 * (spc * sac * sps * cas - cac * sas + cpc * sac * cps * cas), 1e-11);
    EXPECT_NEAR(r.F5_C->z(), 20.0 * (spc * cac * sps * cas + sac * sas + cpc * cac * cps * cas), 1e-11);
  }
}

// I2: gravity in the robot frame is (Wx, −Wy, −Wz) with eq 3's components.
TEST(Invariants, I2_GravityInRobotFrame) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int n = 0; n < 500; ++n) {
    SlipInput in;
    in.robot_attitude = {u(rng), u(rng)};
    in.surfaces = {Surface{{0.05, 0.05}, 0.5}, Surface{{0.1, 0.1}, 0.5}};
    const SlipResult r = EvaluateSlip(in);
    ASSERT_TRUE(r.four_wheel.has_value());
    const Eigen::Vector3d G_c = RotationAA(in.robot_attitude).transpose() * Eigen::Vector3d(0, 0, -255.1);
    const Eigen::Vector3d& Wc = r.four_wheel->W_c;
    EXPECT_NEAR(G_c.x(), Wc.x(), 1e-11);
    EXPECT_NEAR(G_c.y(), -Wc.y(), 1e-11);
    EXPECT_NEAR(G_c.z(), -Wc.z(), 1e-11);
  }
}

// I3: β is the direction of gravity projected on the surface, ε = β + π, and ˢβc is the robot's
// horizontal fall direction h_c expressed in the surface frame (ˢεc its opposite).
TEST(Invariants, I3_FallAndRiseLines) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int n = 0; n < 2000; ++n) {
    const Attitude s{u(rng), u(rng)}, c{u(rng), u(rng)};
    const Eigen::Matrix3d Rs = RotationAA(s);
    const Eigen::Vector3d g_S = Rs.transpose() * Eigen::Vector3d(0, 0, -1);
    if (std::hypot(g_S.x(), g_S.y()) < 1e-6) continue;
    const double beta = std::atan2(g_S.y(), g_S.x());
    EXPECT_NEAR(Wrap(FallLine(s) - beta), 0.0, 1e-10);
    EXPECT_NEAR(std::abs(Wrap(RiseLine(s) - beta)), kPi, 1e-10);
    // h_c: horizontal part of Zc in W.
    const Eigen::Vector3d zc = RotationAA(c).col(2);
    const Eigen::Vector3d h_S = Rs.transpose() * Eigen::Vector3d(zc.x(), zc.y(), 0.0);
    if (std::hypot(h_S.x(), h_S.y()) < 1e-6) continue;
    const double beta_c = std::atan2(h_S.y(), h_S.x());
    EXPECT_NEAR(Wrap(RobotFallLineInSurface(s, c) - beta_c), 0.0, 1e-10);
    EXPECT_NEAR(std::abs(Wrap(RobotRiseLineInSurface(s, c) - beta_c)), kPi, 1e-10);
  }
}

}  // namespace
}  // namespace slipnav::slip
