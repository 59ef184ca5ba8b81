// Four wheels on two surfaces: invariants I9–I11, I13, I14, I16, I17, I19, I23, I24 of slip-model.md §11.
// Where the paper's model violates an invariant, the test checks the violation against the amount
// slip-model.md §11 documents (plausible random configurations), and its absence with combine = load
// where it says so.

#include <gtest/gtest.h>

#include <random>

#include "slipnav/slip/slip_index.h"
#include "test_util.h"

namespace slipnav::slip {
namespace {

using testing::Deg;
using testing::PlausibleRandom;
using testing::Replay;

constexpr ContactCase kFourWheelCases[] = {ContactCase::kFront, ContactCase::kRight, ContactCase::kRear,
                                           ContactCase::kLeft};

// Every ok four-wheel result satisfies the z and M equations of eq 29 exactly, checked
// independently in the world frame (cross products, no process variables).
TEST(Statics, ZAndMomentEquationsHoldInWorldFrame) {
  std::mt19937_64 rng(21);
  int ok = 0;
  for (int n = 0; n < 20000; ++n) {
    SlipInput in = PlausibleRandom(rng, kFourWheelCases[n % 4]);
    in.options.combine = (n / 4) % 2 ? CombineMode::kLoad : CombineMode::kSum;
    const SlipResult r = EvaluateSlip(in);
    if (!r.ok()) continue;
    ++ok;
    const double W = in.robot.weight_N;
    const auto b = testing::FourWheelWorldBalance(in, r);
    ASSERT_NEAR(b.force_along_Zc, 0.0, 1e-9 * W) << Replay(in);
    ASSERT_NEAR(b.moment_about_S1_line, 0.0, 1e-9 * W) << Replay(in);
    // The combined x/y equation holds: w_x·res_x + w_y·res_y = 0 (§7.8).
    const auto& w = *r.four_wheel->combine_weights;
    const auto& res = *r.four_wheel->residuals;
    ASSERT_NEAR(w[0] * res[0] + w[1] * res[1], 0.0, 1e-9 * W) << Replay(in);
    // And the library's separate residuals are the world-frame force balance in the robot frame.
    const Eigen::Vector3d f_C = testing::RotationAA(in.robot_attitude).transpose() * b.force_W;
    ASSERT_NEAR(f_C.x(), res[0], 1e-9 * W);
    ASSERT_NEAR(f_C.y(), res[1], 1e-9 * W);
  }
  EXPECT_GT(ok, 17000);
}

// I9: planar problems are exact statics: pure-pitch front/rear crossings and pure-roll lateral
// crossings balance every force equation, with any CoG and arm state.
TEST(Invariants, I9_PlanarProblemsAreExact) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  int ok = 0;
  for (int n = 0; n < 4000; ++n) {
    const ContactCase cc = kFourWheelCases[n % 4];
    const bool longitudinal = cc == ContactCase::kFront || cc == ContactCase::kRear;
    SlipInput in;
    in.contact_case = cc;
    const double c = Deg(20 * u(rng));
    in.robot_attitude = longitudinal ? Attitude{0.0, c} : Attitude{c, 0.0};
    for (auto& s : in.surfaces) {
      const double a = c + Deg(15 * u(rng));
      s.attitude = longitudinal ? Attitude{0.0, a} : Attitude{a, 0.0};
      s.mu_s = 0.4 + u01(rng);
    }
    in.ee = {40.0 * u01(rng), 1 + n % 2};
    in.arm.theta1_rad = longitudinal ? (n % 3 ? 0.0 : kPi) : (n % 3 ? kPi / 2 : -kPi / 2);
    in.arm.d2_m = in.robot.arm_d2c_m - 0.05 * u01(rng);
    const SlipResult r = EvaluateSlip(in);
    if (!r.ok()) continue;
    ++ok;
    const double W = in.robot.weight_N;
    const auto b = testing::FourWheelWorldBalance(in, r);
    EXPECT_LT(b.force_W.norm(), 1e-8 * W) << Replay(in);
  }
  EXPECT_GT(ok, 3000);
}

// I10: scaling all lengths, or W and F5 together, leaves μ and Is unchanged.
TEST(Invariants, I10_Homogeneity) {
  std::mt19937_64 rng(23);
  for (int n = 0; n < 3000; ++n) {
    const SlipInput in = PlausibleRandom(rng, kFourWheelCases[n % 4]);
    const SlipResult r = EvaluateSlip(in);
    SlipInput len = in;
    const double k = 3.7;
    RobotModel& rb = len.robot;
    for (double* x : {&rb.x_front_m, &rb.x_rear_m, &rb.track_m, &rb.wheel_radius_m, &rb.arm_a1_m, &rb.arm_d2c_m,
                      &rb.cog.ka_m, &rb.cog.kb_m, &rb.cog.kd_m, &rb.cog.kr_m})
      *x *= k;
    len.arm.d2_m = *in.arm.d2_m * k;
    SlipInput force = in;
    force.robot.weight_N *= 0.31;
    force.ee.force_N *= 0.31;
    for (const SlipInput* other : {&len, &force}) {
      const SlipResult o = EvaluateSlip(*other);
      ASSERT_EQ(r.status, o.status) << Replay(in);
      if (!r.ok()) continue;
      EXPECT_NEAR(*r.mu1, *o.mu1, 1e-8 * (1 + *r.mu1)) << Replay(in);
      EXPECT_NEAR(*r.mu2, *o.mu2, 1e-8 * (1 + *r.mu2));
      EXPECT_NEAR(*r.Is1, *o.Is1, 1e-8);
      EXPECT_NEAR(*r.Is2, *o.Is2, 1e-8);
    }
  }
}

// I11: as S2 → S1 with the robot parallel, Is tends to the single-plane value with error O(h).
TEST(Invariants, I11_ContinuityTowardsOnePlane) {
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int tested = 0;
  for (int n = 0; n < 300; ++n) {
    const Attitude a{Deg(20 * u(rng)), Deg(20 * u(rng))};
    if (Inclination(a) < Deg(3)) continue;
    const double eps = RiseLine(a);
    if (std::abs(std::cos(eps) + std::sin(eps)) < 0.2) continue;  // away from the blind line I12
    const ContactCase cc = kFourWheelCases[n % 4];
    const double Is_plane = 1.0 - std::tan(Inclination(a)) / 0.9;
    double previous_error = 1.0;
    const double dir_roll = u(rng), dir_pitch = u(rng);  // one perturbation direction, scaled by h
    for (double h_deg : {0.1, 0.01, 0.001}) {
      SlipInput in = MakeSingleSurfaceInput(Surface{a, 0.9});
      in.contact_case = cc;
      in.surfaces[1].attitude.roll_rad += Deg(h_deg * dir_roll);
      in.surfaces[1].attitude.pitch_rad += Deg(h_deg * dir_pitch);
      const SlipResult r = EvaluateSlip(in);
      ASSERT_TRUE(r.ok()) << Replay(in);
      const double error = std::abs(*r.Isg - Is_plane);
      EXPECT_LT(error, 0.05 * h_deg) << "h = " << h_deg << " deg " << Replay(in);  // O(h), h in degrees
      EXPECT_LE(error, previous_error + 1e-12);
      previous_error = error;
    }
    ++tested;
  }
  EXPECT_GT(tested, 150);
}

// I13: mirror symmetry y → −y. Violated by the paper's sum (documented: |ΔIsg| median 0.04,
// p90 0.37, max 0.97), exact with combine = load (and δ → −δ).
TEST(Invariants, I13_MirrorSymmetry) {
  std::mt19937_64 rng(25);
  std::vector<double> d_sum;
  int load_checked = 0;
  for (int n = 0; n < 8000; ++n) {
    SlipInput in = PlausibleRandom(rng, kFourWheelCases[n % 4]);
    in.options.combine = CombineMode::kSum;
    const SlipResult a = EvaluateSlip(in), b = EvaluateSlip(testing::Mirror(in));
    if (a.ok() && b.ok()) d_sum.push_back(std::abs(*a.Isg - *b.Isg));
    in.options.combine = CombineMode::kLoad;
    const SlipResult c = EvaluateSlip(in), d = EvaluateSlip(testing::Mirror(in));
    ASSERT_EQ(c.status, d.status) << Replay(in);
    if (!c.ok()) continue;
    EXPECT_NEAR(*c.Isg, *d.Isg, 1e-9) << Replay(in);
    EXPECT_NEAR(*c.Is1, *d.Is1, 1e-9);
    EXPECT_NEAR(*c.mu2, *d.mu2, 1e-9);
    EXPECT_NEAR(Wrap(*c.delta1_rad + *d.delta1_rad), 0.0, 1e-9) << Replay(in);
    EXPECT_NEAR(Wrap(*c.delta2_rad + *d.delta2_rad), 0.0, 1e-9);
    ++load_checked;
  }
  EXPECT_GT(load_checked, 6000);
  ASSERT_GT(d_sum.size(), 6000u);
  // Bands around the documented figures, wide enough for a different random draw of §11's ranges.
  EXPECT_GT(testing::Median(d_sum), 0.02);
  EXPECT_LT(testing::Median(d_sum), 0.07);
  EXPECT_GT(testing::Quantile(d_sum, 0.9), 0.25);
  EXPECT_LT(testing::Quantile(d_sum, 0.9), 0.5);
  EXPECT_GT(*std::max_element(d_sum.begin(), d_sum.end()), 0.8);
}

// I14: the x and y equations hold separately only when δ is exact. Documented (sum, plausible
// random): |res_x|/W median 0.008, p90 0.07, p99 0.32.
TEST(Invariants, I14_SeparateForceEquationsFailWithRuleDelta) {
  std::mt19937_64 rng(26);
  std::vector<double> rx;
  for (int n = 0; n < 20000; ++n) {
    const SlipInput in = PlausibleRandom(rng, kFourWheelCases[n % 4]);
    const SlipResult r = EvaluateSlip(in);
    if (r.ok()) rx.push_back(std::abs((*r.four_wheel->residuals)[0]) / in.robot.weight_N);
  }
  ASSERT_GT(rx.size(), 17000u);
  EXPECT_GT(testing::Median(rx), 0.004);
  EXPECT_LT(testing::Median(rx), 0.016);
  EXPECT_GT(testing::Quantile(rx, 0.9), 0.04);
  EXPECT_LT(testing::Quantile(rx, 0.9), 0.12);
  EXPECT_GT(testing::Quantile(rx, 0.99), 0.2);
  EXPECT_LT(testing::Quantile(rx, 0.99), 0.5);
}

// I16: Is is discontinuous where S2 crosses tol_h (documented |ΔIsg| median 0.13): the δ rule jumps.
TEST(Invariants, I16_DiscontinuityAtHorizontalTolerance) {
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  std::vector<double> jumps;
  for (int n = 0; n < 3000; ++n) {
    SlipInput in = PlausibleRandom(rng, kFourWheelCases[n % 4]);
    if (Inclination(in.surfaces[0].attitude) < Deg(2)) continue;  // rule 2b needs S1 inclined
    // S2 at an inclination just below / just above tol_h = 1°, in a random direction.
    const double az = kPi * u(rng);
    auto at = [&](double theta_deg) {
      SlipInput x = in;
      x.surfaces[1].attitude =
          AttitudeFromNormal({std::sin(Deg(theta_deg)) * std::cos(az), std::sin(Deg(theta_deg)) * std::sin(az),
                              std::cos(Deg(theta_deg))});
      return EvaluateSlip(x);
    };
    const SlipResult lo = at(0.999), hi = at(1.001);
    if (!lo.ok() || !hi.ok()) continue;
    EXPECT_EQ(*lo.delta_rule, DeltaRule::kS2Horizontal);
    EXPECT_NE(*hi.delta_rule, DeltaRule::kS2Horizontal);
    jumps.push_back(std::abs(*lo.Isg - *hi.Isg));
  }
  ASSERT_GT(jumps.size(), 1000u);
  EXPECT_GT(testing::Median(jumps), 0.03);
  EXPECT_GT(testing::Quantile(jumps, 0.9), 0.2);
}

// I17: a physically possible state does not always get an Is. Documented: no real root in 2.9%
// of plausible random states (0.3% with load), reversed friction 3.3% (1.0%).
TEST(Invariants, I17_NoRealRootAndReversalRates) {
  std::mt19937_64 rng(28);
  const int count = 20000;
  int none_sum = 0, none_load = 0, rev_sum = 0, rev_load = 0;
  for (int n = 0; n < count; ++n) {
    SlipInput in = PlausibleRandom(rng, kFourWheelCases[n % 4]);
    const SlipResult s = EvaluateSlip(in);
    in.options.combine = CombineMode::kLoad;
    const SlipResult l = EvaluateSlip(in);
    none_sum += s.status == SlipStatus::kNoRealRoot;
    none_load += l.status == SlipStatus::kNoRealRoot;
    rev_sum += s.friction_reversed;
    rev_load += l.friction_reversed;
  }
  const double c = count;
  EXPECT_GT(none_sum / c, 0.015);
  EXPECT_LT(none_sum / c, 0.045);
  EXPECT_LT(none_load / c, 0.008);
  EXPECT_GT(rev_sum / c, 0.02);
  EXPECT_LT(rev_sum / c, 0.05);
  EXPECT_GT(rev_load / c, 0.004);
  EXPECT_LT(rev_load / c, 0.02);
}

// I19: Isi = 1 − ρ(μsi·e_i + f_i)/(ρ·μsi·e_i + f_i), ρ = μ2/μs2, with e_1 = k, f_1 = l.
TEST(Invariants, I19_ClosedFormOfTheIndices) {
  std::mt19937_64 rng(29);
  for (int n = 0; n < 5000; ++n) {
    const SlipInput in = PlausibleRandom(rng, kFourWheelCases[n % 4]);
    const SlipResult r = EvaluateSlip(in);
    if (!r.ok()) continue;
    const auto& pv = *r.four_wheel->process;
    const double rho = *r.mu2 / in.surfaces[1].mu_s;
    const double ms1 = in.surfaces[0].mu_s, ms2 = in.surfaces[1].mu_s;
    const double tol2 = 1e-12 * (1 + std::abs(*r.Is2_raw)), tol1 = 1e-12 * (1 + std::abs(*r.Is1_raw));
    EXPECT_NEAR(*r.Is2_raw, 1 - rho * (ms2 * pv.e + pv.f) / (rho * ms2 * pv.e + pv.f), tol2) << Replay(in);
    EXPECT_NEAR(*r.Is1_raw, 1 - rho * (ms1 * pv.k + pv.l) / (rho * ms1 * pv.k + pv.l), tol1);
    // The couplings e, k come from the final δ: recompute them from the reported δ and Q = Rcᵀ Rs.
    const Eigen::Matrix3d Rc = testing::RotationAA(in.robot_attitude);
    const Eigen::Matrix3d Q2 = Rc.transpose() * testing::RotationAA(in.surfaces[1].attitude);
    const double e = (Q2 * Eigen::Vector3d(std::cos(*r.delta2_rad), std::sin(*r.delta2_rad), 0)).z();
    EXPECT_NEAR(e, pv.e, 1e-12);
  }
}

// I23: the generic moment of §7.2 equals eq 30 (front) and eq 36 (lateral) as printed (with the
// reconstructed p = −y_t).
TEST(Invariants, I23_PrintedMomentEquations) {
  std::mt19937_64 rng(30);
  for (int n = 0; n < 2000; ++n) {
    const ContactCase cc = n % 2 ? ContactCase::kFront : ContactCase::kRight;
    const SlipInput in = PlausibleRandom(rng, cc);
    const SlipResult r = EvaluateSlip(in);
    ASSERT_TRUE(r.four_wheel.has_value());
    const auto& d = *r.four_wheel;
    const RobotModel& rb = in.robot;
    const Eigen::Vector3d cog = testing::CogC(in);
    const double F5x = r.F5_C->x(), F5y = r.F5_C->y(), F5z = r.F5_C->z();
    const double Wx = d.W_c.x(), Wy = d.W_c.y(), Wz = d.W_c.z();
    const double d2 = *in.arm.d2_m, d2c = rb.arm_d2c_m, a1 = rb.arm_a1_m, t1 = in.arm.theta1_rad;
    if (cc == ContactCase::kFront) {
      const double rw = rb.wheel_radius_m, pc = in.robot_attitude.pitch_rad;
      const double dxf = rw * std::sin(pc - in.surfaces[1].attitude.pitch_rad);
      const double dxr = rw * std::sin(pc - in.surfaces[0].attitude.pitch_rad);
      const double p = rb.x_front_m + rb.x_rear_m - dxr + dxf;
      const double q = F5z * (rb.x_rear_m - dxr + a1 * std::cos(t1)) - F5x * (d2 - d2c) -
                       Wz * (rb.x_rear_m - dxr + cog.x()) - Wx * cog.z();
      EXPECT_NEAR(d.p, p, 1e-12);
      EXPECT_NEAR(d.q, q, 1e-10);
    } else {
      const double yt = rb.track_m;
      const double q = -F5z * (yt / 2 - a1 * std::sin(t1)) - F5y * (d2 - d2c) + Wz * (yt / 2 - cog.y()) +
                       Wy * cog.z();
      EXPECT_NEAR(d.p, -yt, 1e-12);
      EXPECT_NEAR(d.q, q, 1e-10);
    }
  }
}

// I24: forcing δ + π (override) reproduces |μ| and Is of a friction_reversed result.
TEST(Invariants, I24_ReversalEqualsTurnedDirections) {
  std::mt19937_64 rng(31);
  int reversed = 0;
  for (int n = 0; n < 20000 && reversed < 200; ++n) {
    const SlipInput in = PlausibleRandom(rng, kFourWheelCases[n % 4]);
    const SlipResult r = EvaluateSlip(in);
    if (!r.ok() || !r.friction_reversed) continue;
    ++reversed;
    SlipInput forced = in;
    // The reported δ are the final (turned) directions; force them directly.
    forced.options.delta_override_rad = std::array<double, 2>{*r.delta1_rad, *r.delta2_rad};
    const SlipResult f = EvaluateSlip(forced);
    ASSERT_TRUE(f.ok()) << Replay(forced);
    EXPECT_FALSE(f.friction_reversed) << Replay(forced);
    EXPECT_NEAR(*f.mu2, *r.mu2, 1e-9) << Replay(in);
    EXPECT_NEAR(*f.Isg, *r.Isg, 1e-9);
    EXPECT_NEAR(*f.N_s1_lim, *r.N_s1_lim, 1e-7);
  }
  EXPECT_GE(reversed, 100);
}

}  // namespace
}  // namespace slipnav::slip
