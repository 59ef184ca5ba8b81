// Which wheels carry load: the chassis on compliant contacts (docs/contact-margin.md G9) against
// loads worked out by hand (equal compliance plus the twist on a rectangle, a triple's loads from
// the three equilibrium equations), the equilibrium and spring residuals of random rests, and the
// uncertainty band against the nominal rests of the heights it spans.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include <Eigen/Dense>

#include "slipnav/slip/wheel_loads.h"

namespace slipnav::slip {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kW = 100.0;       // weight [N]
constexpr double kDelta = 0.002;   // deflection under a quarter of it [m]

// Wheels at (±0.2, ±0.2) in FL, FR, RL, RR order, on level ground, the CoG at (x, y, 0.3).
ChassisSupportInput Square(double x_g, double y_g) {
  ChassisSupportInput in;
  in.contact_xy_m = {Vector2d(0.2, 0.2), Vector2d(0.2, -0.2), Vector2d(-0.2, 0.2), Vector2d(-0.2, -0.2)};
  in.force_N = {0, 0, -kW};
  in.moment_Nm = Vector3d(x_g, y_g, 0.3).cross(in.force_N);
  in.deflection_m = kDelta;
  return in;
}

void ExpectLoads(const WheelSet& s, const std::array<double, 4>& want) {
  for (int w = 0; w < 4; ++w) {
    EXPECT_NEAR(s.load_N[w], want[w], 1e-9) << "wheel " << w;
    EXPECT_EQ(s.loaded[w], want[w] > 0.0 || s.Lifted() != w) << "wheel " << w;
  }
}

// CoG over the centre, the rear right wheel's ground lowered by g: the chassis cannot follow the
// twist, the springs take it: FL and RR lose k·g/4, FR and RL gain it (k = W/4 / δ), until RR
// lifts at g = 4δ (and FL with it); then the CoG lies on the FR–RL diagonal, which carries all of
// it.
TEST(WheelLoads, ATwistedSquareSharesByCompliance) {
  ChassisSupportInput in = Square(0.0, 0.0);
  const double k = 0.25 * kW / kDelta;
  for (const double g : {0.0, kDelta, 2 * kDelta, 3.9 * kDelta}) {
    in.ground_gap_m = {0, 0, 0, g};
    const ChassisSupport s = SupportingWheels(in);
    ASSERT_TRUE(s.nominal) << g;
    EXPECT_EQ(s.nominal->Lifted(), -1) << g;
    const double d = k * g / 4.0;
    ExpectLoads(*s.nominal, {kW / 4 - d, kW / 4 + d, kW / 4 + d, kW / 4 - d});
    EXPECT_NEAR(s.twist_m, g / 2.0, 1e-15);
    EXPECT_EQ(s.candidates.size(), 1u);
  }
  in.ground_gap_m = {0, 0, 0, 4.1 * kDelta};
  const ChassisSupport s = SupportingWheels(in);
  ASSERT_TRUE(s.nominal);
  EXPECT_TRUE(s.nominal->Lifted() == 0 || s.nominal->Lifted() == 3) << s.nominal->Lifted();
  ExpectLoads(*s.nominal, {0.0, kW / 2, kW / 2, 0.0});
}

// CoG at (0.05, 0.03): the equal-compliance loads are W (1/4 + x_g x_i / Σx² + y_g y_i / Σy²) =
// 35, 27.5, 22.5, 15 N, so RR lifts first as its ground drops (at a twist of 15 N / (k/2), g = 2.4δ)
// and RL first as RR's ground rises (22.5 N / (k/2), g = −3.6δ). On FL, FR, RL the three equations
// N_FL + N_FR + N_RL = W, 0.2 (N_FL + N_FR − N_RL) = 0.05 W, 0.2 (N_FL − N_FR + N_RL) = 0.03 W give
// 20, 42.5, 37.5 N; on FL, FR, RR: 57.5, 5, 37.5 N.
TEST(WheelLoads, AnOffCentreCogLiftsTheLightestWheelAsWorkedOutByHand) {
  ChassisSupportInput in = Square(0.05, 0.03);
  in.ground_gap_m = {0, 0, 0, 0};
  ExpectLoads(*SupportingWheels(in).nominal, {35.0, 27.5, 22.5, 15.0});
  in.ground_gap_m = {0, 0, 0, 2.39 * kDelta};
  EXPECT_EQ(SupportingWheels(in).nominal->Lifted(), -1);
  in.ground_gap_m = {0, 0, 0, 2.41 * kDelta};
  ExpectLoads(*SupportingWheels(in).nominal, {20.0, 42.5, 37.5, 0.0});
  in.ground_gap_m = {0, 0, 0, -3.59 * kDelta};
  EXPECT_EQ(SupportingWheels(in).nominal->Lifted(), -1);
  in.ground_gap_m = {0, 0, 0, -3.61 * kDelta};
  ExpectLoads(*SupportingWheels(in).nominal, {57.5, 5.0, 0.0, 37.5});
  const std::optional<std::array<double, 4>> t = TripleLoads(in, 3);
  ASSERT_TRUE(t);
  EXPECT_NEAR((*t)[0], 20.0, 1e-9);
  EXPECT_NEAR((*t)[1], 42.5, 1e-9);
  EXPECT_NEAR((*t)[2], 37.5, 1e-9);
}

// Heights off by up to u in the twist's signs move the twist by 2u on a square: with level ground
// and the CoG at (0.05, 0.03), RR can lift from 2u > 1.2δ and RL from 2u > 1.8δ.
TEST(WheelLoads, TheUncertaintyBandAddsTheSetsWithinReach) {
  ChassisSupportInput in = Square(0.05, 0.03);
  const auto lifted = [&](double u) {
    in.height_uncertainty_m = u;
    std::set<int> out;
    for (const WheelSet& s : SupportingWheels(in).candidates) out.insert(s.Lifted());
    return out;
  };
  EXPECT_EQ(lifted(0.0), (std::set<int>{-1}));
  EXPECT_EQ(lifted(0.55 * kDelta), (std::set<int>{-1}));
  EXPECT_EQ(lifted(0.65 * kDelta), (std::set<int>{-1, 3}));
  EXPECT_EQ(lifted(0.95 * kDelta), (std::set<int>{-1, 2, 3}));
}

// A random chassis (wheelbase, track and the contact shifts of two surfaces), weight and arm force
// inside it, and ground gaps of up to 1 cm.
ChassisSupportInput RandomChassis(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double xf = 0.2 + 0.05 * u(rng), xr = 0.2 + 0.05 * u(rng), t = 0.2 + 0.05 * u(rng);
  const double dl = 0.01 * u(rng), dr = 0.01 * u(rng), df = 0.01 * u(rng);
  ChassisSupportInput in;
  in.contact_xy_m = {Vector2d(xf + df + dl, t), Vector2d(xf + df + dr, -t), Vector2d(-xr + dl, t),
                     Vector2d(-xr + dr, -t)};
  in.force_N = Vector3d(30 * u(rng), 30 * u(rng), -250.0 + 20 * u(rng));
  const Vector3d cog(0.12 * u(rng), 0.12 * u(rng), 0.2 + 0.1 * u(rng));
  in.moment_Nm = cog.cross(in.force_N);
  for (double& g : in.ground_gap_m) g = 0.01 * u(rng);
  in.deflection_m = 0.001 + 0.004 * (0.5 + 0.5 * u(rng));
  return in;
}

// Every nominal rest balances G9a, its loads are not negative, the loaded springs' compressions
// N_i/k + g_i lie on one plane (the rigid chassis) and the lifted wheel's ground is not above it.
TEST(WheelLoads, RandomRestsBalanceAndTheirSpringsFitOneRigidChassis) {
  std::mt19937 rng(7);
  int triples = 0, quads = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const ChassisSupportInput in = RandomChassis(rng);
    const ChassisSupport s = SupportingWheels(in);
    ASSERT_TRUE(s.nominal) << trial;
    const WheelSet& r = *s.nominal;
    const double k = -0.25 * in.force_N.z() / in.deflection_m;
    Vector3d sum = Vector3d::Zero();  // Σ N, Σ N x, Σ N y
    Eigen::Matrix<double, 4, 3> rows;
    Eigen::Vector4d h;
    for (int w = 0; w < 4; ++w) {
      const Vector2d& p = in.contact_xy_m[w];
      EXPECT_GE(r.load_N[w], 0.0);
      sum += r.load_N[w] * Vector3d(1.0, p.x(), p.y());
      rows.row(w) << 1.0, p.x(), p.y();
      h[w] = r.load_N[w] / k + in.ground_gap_m[w];
    }
    EXPECT_NEAR(sum[0], -in.force_N.z(), 1e-9);
    EXPECT_NEAR(sum[1], in.moment_Nm.y(), 1e-9);
    EXPECT_NEAR(sum[2], -in.moment_Nm.x(), 1e-9);
    const int j = r.Lifted();
    if (j < 0) {
      ++quads;
      const Vector3d plane = rows.colPivHouseholderQr().solve(h);
      EXPECT_LT((rows * plane - h).norm(), 1e-12);
    } else {
      ++triples;
      EXPECT_EQ(r.load_N[j], 0.0);
      Eigen::Matrix3d a;
      Vector3d b;
      for (int w = 0, i = 0; w < 4; ++w)
        if (w != j) a.row(i) = rows.row(w), b[i++] = h[w];
      const Vector3d plane = a.partialPivLu().solve(b);
      EXPECT_LE(rows.row(j).dot(plane), in.ground_gap_m[j] + 1e-12) << "the lifted wheel's spring is compressed";
    }
  }
  EXPECT_GT(quads, 50);
  EXPECT_GT(triples, 50);
}

// The band's sets are the nominal sets of the heights it spans: every wheel's gap moved by t·u in
// each of the 16 sign patterns, for t over [−1, 1].
TEST(WheelLoads, TheBandHoldsTheNominalSetsOfEveryHeightWithinIt) {
  std::mt19937 rng(11);
  int widened = 0;
  for (int trial = 0; trial < 200; ++trial) {
    ChassisSupportInput in = RandomChassis(rng);
    in.height_uncertainty_m = 0.002;
    std::set<int> band;
    for (const WheelSet& s : SupportingWheels(in).candidates) band.insert(s.Lifted());
    std::set<int> seen;
    for (int pattern = 0; pattern < 16; ++pattern)
      for (int step = -50; step <= 50; ++step) {
        ChassisSupportInput q = in;
        q.height_uncertainty_m = 0.0;
        for (int w = 0; w < 4; ++w) q.ground_gap_m[w] += ((pattern >> w) & 1 ? 1.0 : -1.0) * 0.002 * step / 50.0;
        const ChassisSupport s = SupportingWheels(q);
        if (s.nominal) seen.insert(s.nominal->Lifted());
      }
    EXPECT_EQ(band, seen) << trial;
    widened += band.size() > 1;
  }
  EXPECT_GT(widened, 20);
}

TEST(WheelLoads, NoRestWhereTheChassisTipsOrTheInputIsBad) {
  EXPECT_FALSE(SupportingWheels(Square(0.25, 0.0)).nominal);  // CoG beyond the front axle
  ChassisSupportInput in = Square(0.0, 0.0);
  in.ground_gap_m[2] = std::nan("");
  EXPECT_FALSE(SupportingWheels(in).nominal);
  in = Square(0.0, 0.0);
  in.force_N = -in.force_N;  // pulled off the ground
  EXPECT_FALSE(SupportingWheels(in).nominal);
  in = Square(0.0, 0.0);
  in.deflection_m = 0.0;
  EXPECT_FALSE(SupportingWheels(in).nominal);
  in = Square(0.0, 0.0);
  in.height_uncertainty_m = -1.0;
  EXPECT_FALSE(SupportingWheels(in).nominal);
  in = Square(0.0, 0.0);
  in.contact_xy_m[1] = in.contact_xy_m[0];
  in.contact_xy_m[3] = in.contact_xy_m[2];  // the four on one line
  EXPECT_FALSE(SupportingWheels(in).nominal);
}

}  // namespace
}  // namespace slipnav::slip
