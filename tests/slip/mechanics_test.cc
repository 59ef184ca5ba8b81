// The mechanics model (DeltaModel::kMechanics, docs/mechanics-model.md), tested like the paper's:
// all six equilibrium equations wheel by wheel (checked in the world frame with the test's own
// contact points), the single-plane closed form including the paper's blind direction (I12),
// exact mirror symmetry (I13), continuity where the rules jump (I16), a solution wherever the
// statics allow one (I17), and agreement with the paper model on the planar cases where its rules
// are exact (I9). Optimality against an independent convex solver: mechanics_reference (CVXOPT).

#include <gtest/gtest.h>

#include <random>

#include "test_util.h"

namespace slipnav::slip {
namespace {

using testing::Deg;

SlipInput Mechanics(SlipInput in) {
  in.options.delta_model = DeltaModel::kMechanics;
  return in;
}

// Wheel contact points in C, written from slip-model.md §3.2, §3.6: S2 pair first, +side first.
std::array<Eigen::Vector3d, 4> Wheels(const SlipInput& in) {
  const RobotModel& r = in.robot;
  const double phic = in.robot_attitude.pitch_rad, h = r.track_m / 2;
  auto dx = [&](int s) { return r.wheel_radius_m * std::sin(phic - in.surfaces[s].attitude.pitch_rad); };
  switch (in.contact_case) {
    case ContactCase::kFront:
      return {Eigen::Vector3d(r.x_front_m + dx(1), h, 0), Eigen::Vector3d(r.x_front_m + dx(1), -h, 0),
              Eigen::Vector3d(-r.x_rear_m + dx(0), h, 0), Eigen::Vector3d(-r.x_rear_m + dx(0), -h, 0)};
    case ContactCase::kRear:
      return {Eigen::Vector3d(-r.x_rear_m + dx(1), h, 0), Eigen::Vector3d(-r.x_rear_m + dx(1), -h, 0),
              Eigen::Vector3d(r.x_front_m + dx(0), h, 0), Eigen::Vector3d(r.x_front_m + dx(0), -h, 0)};
    case ContactCase::kRight:
      return {Eigen::Vector3d(r.x_front_m, -h, 0), Eigen::Vector3d(-r.x_rear_m, -h, 0),
              Eigen::Vector3d(r.x_front_m, h, 0), Eigen::Vector3d(-r.x_rear_m, h, 0)};
    default:
      return {Eigen::Vector3d(r.x_front_m, h, 0), Eigen::Vector3d(-r.x_rear_m, h, 0),
              Eigen::Vector3d(r.x_front_m, -h, 0), Eigen::Vector3d(-r.x_rear_m, -h, 0)};
  }
}

// Force and moment balance of the rigid body in W with the reported wheel forces at the test's own
// contact points; every wheel pushes; each pair's resultant uses the fraction ρ* of its surface's
// cone or less.
struct Balance {
  double force_N, moment_Nm, worst_cone_excess;
};
Balance CheckWheels(const SlipInput& in, const SlipResult& r) {
  const MechanicsDiagnostics& md = *r.four_wheel->mechanics;
  const Eigen::Matrix3d Rc = testing::RotationAA(in.robot_attitude);
  const auto p = Wheels(in);
  const Eigen::Vector3d G(0, 0, -in.robot.weight_N);
  const Eigen::Matrix3d Re = testing::RotationAA(in.surfaces[in.ee.surface - 1].attitude);
  const Eigen::Vector3d F5 = in.ee.force_N * (Re * Eigen::Vector3d::UnitZ());
  Eigen::Vector3d force = G + F5, moment = (Rc * testing::CogC(in)).cross(G) + (Rc * testing::EeC(in)).cross(F5);
  std::array<Eigen::Vector3d, 2> pair_W = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // S1, S2
  for (int w = 0; w < 4; ++w) {
    const Eigen::Vector3d f_W = Rc * md.wheel_force_C[w];
    force += f_W;
    moment += (Rc * p[w]).cross(f_W);
    const Eigen::Vector3d n = testing::RotationAA(in.surfaces[w < 2 ? 1 : 0].attitude) * Eigen::Vector3d::UnitZ();
    EXPECT_GT(n.dot(f_W), 0.0) << "wheel " << w << " pulls";
    pair_W[w < 2 ? 1 : 0] += f_W;
  }
  double excess = 0.0;
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d n = testing::RotationAA(in.surfaces[s].attitude) * Eigen::Vector3d::UnitZ();
    const double fn = n.dot(pair_W[s]), ft = (pair_W[s] - fn * n).norm();
    excess = std::max(excess, ft - md.rho * in.surfaces[s].mu_s * fn);
  }
  return {force.norm(), moment.norm(), excess};
}

TEST(Mechanics, SinglePlaneClosedFormIncludingThePapersBlindDirection) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    Surface s;
    s.attitude = {Deg(25.0 * u(rng)), Deg(25.0 * u(rng))};
    if (i % 4 == 0) s.attitude.pitch_rad = std::atan(std::sin(s.attitude.roll_rad));  // I12: tan φ = sin α
    s.mu_s = 0.8;
    SlipInput in = Mechanics(MakeSingleSurfaceInput(s));
    in.contact_case = static_cast<ContactCase>(i % 4);
    const SlipResult r = EvaluateSlip(in);
    ASSERT_TRUE(r.ok()) << ToString(r.status) << " " << testing::Replay(in);
    const double expect = 1.0 - std::tan(Inclination(s.attitude)) / s.mu_s;  // I4
    EXPECT_NEAR(*r.Is1_raw, expect, 1e-9) << testing::Replay(in);
    EXPECT_NEAR(*r.Is2_raw, expect, 1e-9) << testing::Replay(in);
    const Balance b = CheckWheels(in, r);
    EXPECT_LE(b.force_N, 1e-9 * in.robot.weight_N);
    EXPECT_LE(b.moment_Nm, 1e-9 * in.robot.weight_N);
  }
}

// Plausible random two-surface states (slip-model.md §11): every six equations hold wheel by wheel, every
// wheel pushes and stays in its cone at the fraction ρ*; the mirror image gives the same indices
// and the mirrored δ; and a solution exists wherever both pair loads are positive.
TEST(Mechanics, EquilibriumMirrorSymmetryAndExistenceOnPlausibleRandomStates) {
  std::mt19937_64 rng(20261213);
  int ok = 0, lift = 0, other = 0, paper_fail = 0;
  double worst_force = 0, worst_moment = 0, worst_mirror = 0;
  for (int i = 0; i < 20000; ++i) {
    const ContactCase cc = static_cast<ContactCase>(i % 4);
    SlipInput in = Mechanics(testing::PlausibleRandom(rng, cc, i % 3 != 0, i % 5 == 0));
    const SlipResult r = EvaluateSlip(in);
    SlipInput paper = in;
    paper.options.delta_model = DeltaModel::kRules;
    const SlipResult rp = EvaluateSlip(paper);
    if (r.status == SlipStatus::kLiftOff) {
      ++lift;
      continue;
    }
    if (!r.ok()) {
      ++other;
      ADD_FAILURE() << ToString(r.status) << " " << testing::Replay(in);
      continue;
    }
    ++ok;
    if (!rp.ok()) ++paper_fail;
    const Balance b = CheckWheels(in, r);
    worst_force = std::max(worst_force, b.force_N / in.robot.weight_N);
    worst_moment = std::max(worst_moment, b.moment_Nm / in.robot.weight_N);
    EXPECT_LE(b.worst_cone_excess, 1e-9 * in.robot.weight_N) << testing::Replay(in);
    const SlipResult m = EvaluateSlip(testing::Mirror(in));
    ASSERT_TRUE(m.ok()) << testing::Replay(in);
    worst_mirror = std::max({worst_mirror, std::abs(*m.Isg - *r.Isg), std::abs(*m.Is1_raw - *r.Is1_raw)});
    if (*r.mu2 > 1e-6) {
      EXPECT_NEAR(std::sin(*m.delta2_rad + *r.delta2_rad), 0.0, 1e-7) << testing::Replay(in);
    }
  }
  std::printf("mechanics on 20000 plausible states: %d ok, %d lift-off, %d other; the paper's model fails on %d "
              "of the ok ones; worst |force| %.1e W, |moment| %.1e W·m, mirror |dIs| %.1e\n",
              ok, lift, other, paper_fail, worst_force, worst_moment, worst_mirror);
  EXPECT_EQ(other, 0);
  EXPECT_GT(ok, 19000);
  EXPECT_LE(worst_force, 1e-9);
  EXPECT_LE(worst_moment, 1e-9);
  EXPECT_LE(worst_mirror, 1e-9);  // exact up to rounding (the paper's model: median 0.04, max 0.97)
}

// I16: where the rules switch (S2 crossing tol_h = 1° of level, Δβ crossing 90°) the paper's index
// jumps; the mechanics index moves by O(h).
TEST(Mechanics, ContinuousWhereTheRulesJump) {
  SlipInput in;
  in.contact_case = ContactCase::kFront;
  in.surfaces[0] = {{Deg(0.0), Deg(-5.0)}, 0.6};
  in.robot_attitude = {Deg(-0.5), Deg(2.0)};
  double worst_mech = 0.0, worst_paper = 0.0;
  for (double roll : {-3.0, -1.0, 0.0, 1.0, 3.0}) {
    SlipInput a = in, b = in;
    a.surfaces[1] = {{Deg(roll), Deg(0.999)}, 0.6};  // just level within tol_h …
    b.surfaces[1] = {{Deg(roll), Deg(1.001)}, 0.6};  // … and just beyond it
    const SlipResult pa = EvaluateSlip(a), pb = EvaluateSlip(b);
    const SlipResult ma = EvaluateSlip(Mechanics(a)), mb = EvaluateSlip(Mechanics(b));
    ASSERT_TRUE(ma.ok() && mb.ok());
    worst_mech = std::max(worst_mech, std::abs(*ma.Isg - *mb.Isg));
    if (pa.ok() && pb.ok()) worst_paper = std::max(worst_paper, std::abs(*pa.Isg - *pb.Isg));
  }
  EXPECT_LE(worst_mech, 1e-3);
  std::printf("across tol_h: |dIsg| mechanics %.2e, paper %.2e\n", worst_mech, worst_paper);
}

// I9: pure-pitch front crossings and pure-roll lateral crossings with the CoG and the arm in the
// symmetry plane are exact statics for the paper's equations too. Given the mechanics model's δ
// (delta_override), the paper's quadratic (an independent solution path) gives the same state; and
// the paper's own rule δ never needs less friction than the mechanics model, which minimises it.
TEST(Mechanics, AgreesWithThePaperOnThePlanarCases) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  int compared = 0, same_as_rules = 0, rules_ok = 0;
  for (int i = 0; i < 3000; ++i) {
    SlipInput in;
    const bool front = i % 2 == 0;
    in.contact_case = front ? ContactCase::kFront : ContactCase::kRight;
    auto att = [&](double a) { return front ? Attitude{0.0, Deg(a)} : Attitude{Deg(a), 0.0}; };
    in.robot_attitude = att(15.0 * u(rng));
    in.surfaces[0] = {att(15.0 * u(rng)), 0.4 + 0.6 * u01(rng)};
    in.surfaces[1] = {att(15.0 * u(rng)), 0.4 + 0.6 * u01(rng)};
    in.arm.theta1_rad = u01(rng) < 0.5 ? 0.0 : kPi;  // arm and CoG on the plane of the problem
    in.robot.cog.kb_m = 0.0;
    in.ee.force_N = 40.0 * u01(rng);
    const SlipResult m = EvaluateSlip(Mechanics(in));
    if (m.status == SlipStatus::kLiftOff) continue;
    ASSERT_TRUE(m.ok()) << ToString(m.status) << " " << testing::Replay(in);
    if (*m.mu2 < 1e-6 || *m.mu1 < 1e-6) continue;  // δ undefined without friction
    SlipInput given = in;
    given.options.delta_override_rad = std::array<double, 2>{*m.delta1_rad, *m.delta2_rad};
    const SlipResult p = EvaluateSlip(given);
    ASSERT_TRUE(p.ok()) << ToString(p.status) << " " << testing::Replay(given);
    ++compared;
    EXPECT_FALSE(p.friction_reversed) << testing::Replay(given);
    EXPECT_NEAR(*m.Is1_raw, *p.Is1_raw, 1e-8) << testing::Replay(given);
    EXPECT_NEAR(*m.Is2_raw, *p.Is2_raw, 1e-8) << testing::Replay(given);
    EXPECT_NEAR(*m.N_s1, *p.N_s1, 1e-8 * in.robot.weight_N) << testing::Replay(given);
    EXPECT_NEAR(*m.mu2, *p.mu2, 1e-9) << testing::Replay(given);
    const SlipResult rules = EvaluateSlip(in);
    if (!rules.ok()) continue;
    ++rules_ok;
    EXPECT_GE(*rules.mu2 / in.surfaces[1].mu_s, *m.mu2 / in.surfaces[1].mu_s - 1e-9) << testing::Replay(in);
    if (std::abs(*rules.Isg - *m.Isg) < 1e-8) ++same_as_rules;
  }
  std::printf("planar: %d compared; the rules' δ gives the same state in %d of %d\n", compared, same_as_rules, rules_ok);
  EXPECT_GT(compared, 2000);
}

}  // namespace
}  // namespace slipnav::slip
