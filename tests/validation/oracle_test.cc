// The validation harness itself, on a reduced set of runs: the single-surface oracle (slip-model.md §12.1)
// in MuJoCo, one two-surface run whose statics the engine and the core share, and the beyond-the-
// paper models on a compound slope and on planes turned in two directions.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Geometry>

#include "compare.h"
#include "slipnav/slip/contact_margin.h"
#include "slipnav/slip/wheel_loads.h"
#include "protocols.h"

namespace slipnav::validation {
namespace {

// On one plane of roll α with μs = 0.522 the engine starts to slide within 1° of atan(0.522) =
// 27.56°, where the slip core says Isg = 0.
TEST(Validation, SingleSurfaceOracle) {
  const double start = 24.0;
  const RunResult r = RunProtocol(SingleSurfaceOracle(start, 0.5));
  ASSERT_TRUE(r.sim_onset_deg.has_value()) << "the engine never slid";
  const double alpha_lim = slip::RadToDeg(std::atan(0.522));
  EXPECT_NEAR(start + *r.sim_onset_deg, alpha_lim, 1.0);
  ASSERT_TRUE(r.variants[0].onset_deg.has_value());
  EXPECT_NEAR(start + *r.variants[0].onset_deg, alpha_lim, 0.05);  // sampled every 0.005°
  // Before the onset the engine's contact forces are the single-plane statics (slip-model.md I4):
  // N = W cos α over the four wheels, μ = tan α.
  const SimSample& s = r.sim.samples[r.sim.samples.size() / 4];
  ASSERT_FALSE(r.sim.onset && *r.sim.onset <= r.sim.samples.size() / 4);
  const double alpha = slip::DegToRad(start) + s.turned_rad, W = 255.1;
  EXPECT_NEAR(s.normal_sum_N[0] + s.normal_sum_N[1], W * std::cos(alpha), 0.01 * W);
  // Over all four wheels; how the friction splits between the pairs is statically indeterminate
  // (the engine's contact compliance decides it; the paper's model assumes μ1/μs1 = μ2/μs2).
  const double total_mu =
      (s.friction_W[0] + s.friction_W[1]).norm() / (s.normal_sum_N[0] + s.normal_sum_N[1]);
  EXPECT_NEAR(total_mu, std::tan(alpha), 0.005);
  // And the slip core, fed the engine's attitude, agrees on the pair loads.
  const auto& m = r.variants[0].results[r.sim.samples.size() / 4];
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(*m.N_s1, s.normal_sum_N[0], 0.02 * W);
  EXPECT_NEAR(*m.N_s2, s.normal_sum_N[1], 0.02 * W);
}

}  // namespace
}  // namespace slipnav::validation

namespace slipnav::validation {
namespace {

// One four-wheel run of the full set, shortened (the surface turns at 1°/s instead of 0.25°/s):
// the right pair on a rolling S2 with F5 = 30 N. The engine slides, the paper's model reaches
// Isg = 0 within 1° of it, and the model's normal sums stay within 10 % of the engine's before.
TEST(Validation, ShortFourWheelRun) {
  Protocol p;
  for (const Protocol& q : FourWheelProtocols())
    if (q.id == "c-F30") p = q;
  ASSERT_EQ(p.id, "c-F30");
  p.experiment.surfaces[1].rate_rad_s = slip::DegToRad(1.0);
  p.experiment.duration_s = 60.0;
  const RunResult r = RunProtocol(p);
  ASSERT_TRUE(r.sim_onset_deg.has_value());
  ASSERT_TRUE(r.variants[0].onset_deg.has_value());
  EXPECT_NEAR(*r.variants[0].onset_deg, *r.sim_onset_deg, 1.0);
  EXPECT_GT(r.variants[0].normal_s1.n, 100);
  EXPECT_LT(r.variants[0].normal_s1.mape_pct, 10.0);
  EXPECT_LT(r.variants[0].normal_s2.mape_pct, 10.0);
}

}  // namespace
}  // namespace slipnav::validation

namespace slipnav::validation {
namespace {

const Protocol& FindProtocol(const std::string& id) {
  static const std::vector<Protocol> all = CompoundProtocols();
  for (const Protocol& q : all)
    if (q.id == id) return q;
  throw std::runtime_error("no protocol " + id);
}
size_t VariantIndex(const std::string& name) {
  const auto v = Variants();
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i].name == name) return i;
  throw std::runtime_error("no variant " + name);
}

// A front crossing on a 10° cross-slope: the engine slides at about 38.5°; the mechanics model and
// the contact-set margin predict it within 1°, where the paper's rules warn more than 5° early.
TEST(Validation, CompoundSlopeMechanics) {
  const RunResult r = RunProtocol(FindProtocol("g-F0"));
  ASSERT_TRUE(r.sim_onset_deg.has_value());
  for (const char* name : {"mechanics", "contact_set"}) {
    const auto& o = r.variants[VariantIndex(name)].onset_deg;
    ASSERT_TRUE(o.has_value()) << name;
    EXPECT_NEAR(*o, *r.sim_onset_deg, 1.0) << name;
  }
  const auto& paper = r.variants[VariantIndex("sum_rules")].onset_deg;
  ASSERT_TRUE(paper.has_value());
  EXPECT_LT(*paper, *r.sim_onset_deg - 5.0);
}

// S2 turned about a hinge 45° off the axes with F5 = 30 N: a rigid robot on the two planes stands
// on three wheels (its axles cannot twist). The contact-set margin, given the wheels within 1 mm of
// their planes, predicts the engine's onset within 1° and is at most 0.05 when the engine slides.
TEST(Validation, TwoDirectionsOnThreeWheels) {
  const RunResult r = RunProtocol(FindProtocol("k-F30"));
  ASSERT_TRUE(r.sim.onset.has_value());
  const SimSample& at = r.sim.samples[*r.sim.onset];
  EXPECT_EQ(std::count(at.wheel_contact.begin(), at.wheel_contact.end(), true), 3);
  const VariantResult& cs = r.variants[VariantIndex("contact_set")];
  ASSERT_TRUE(cs.onset_deg.has_value());
  EXPECT_NEAR(*cs.onset_deg, *r.sim_onset_deg, 1.0);
  EXPECT_LE(cs.results[*r.sim.onset].SafeIsg(), 0.05);
}

}  // namespace
}  // namespace slipnav::validation

namespace slipnav::validation {
namespace {

// A tall robot on a plane of μs = 1.0 tips before it slides, with the arm ahead, swung downhill or
// uphill, or raised: the engine lifts its uphill wheels within 1° of where the tip-over margin,
// fed the engine's attitude, reaches 0, which is the closed form atan((y_t/2 ± y_g)/z_g). The
// paper's index sees nothing there: it is the single-plane value 1 − tan α/μs > 0. The mechanics
// model reports a lifted pair (lift_off, which the planner treats as unsafe) by then, but early.
TEST(Validation, TipsBeforeItSlides) {
  const auto variants = Variants();
  const auto variant = [&](const std::string& name) {
    size_t k = 0;
    while (variants[k].name != name) ++k;
    return variants[k];
  };
  for (const Protocol& p : TipOverProtocols()) {
    SCOPED_TRACE(p.id + ": " + p.description);
    const SimExperiment& e = p.experiment;
    const SimRun run = Simulate(e);
    const std::optional<double> engine = EngineTipOnsetDeg(run), model = ModelTipOnsetDeg(p, run);
    ASSERT_TRUE(engine.has_value()) << "the engine's robot never tipped";
    ASSERT_TRUE(model.has_value()) << "the model never predicted tipping";
    EXPECT_NEAR(*model, *engine, 1.0);
    const double start_deg = slip::RadToDeg(e.surfaces[0].initial.roll_rad);
    const double yg = e.robot.cog.kb_m + e.robot.cog.kr_m * std::sin(e.arm.theta1_rad);
    const double zg = e.robot.cog.kc * *e.arm.d2_m + e.robot.cog.kd_m;
    const double closed_deg = slip::RadToDeg(std::atan((0.5 * e.robot.track_m + yg) / zg));
    EXPECT_NEAR(start_deg + *model, closed_deg, 0.05);  // sampled every 0.005°
    // No wheel slid on the plane before the uphill wheels lifted.
    size_t at = 0;
    while (slip::RadToDeg(run.samples[at].turned_rad) < *engine) ++at;
    EXPECT_TRUE(!run.onset || *run.onset >= at) << "a wheel slid before the robot tipped";
    const SimSample& s = run.samples[at];
    const slip::SlipResult paper = slip::EvaluateSlip(ModelInput(p, s, variant("sum_rules")));
    ASSERT_TRUE(paper.ok()) << slip::ToString(paper.status);
    const double alpha = e.surfaces[0].initial.roll_rad + s.turned_rad;
    EXPECT_NEAR(paper.SafeIsg(), 1.0 - std::tan(alpha) / e.surfaces[0].mu_s, 0.01);
    EXPECT_GT(paper.SafeIsg(), 0.1);
    const slip::SlipResult mech = slip::EvaluateSlip(ModelInput(p, s, variant("mechanics")));
    EXPECT_EQ(mech.status, slip::SlipStatus::kLiftOff) << slip::ToString(mech.status);
    std::printf("%s: the engine tips at %.2f deg, the tip-over margin says %.2f, the closed form %.2f; Isg there %.3f\n",
                p.id.c_str(), start_deg + *engine, start_deg + *model, closed_deg, paper.SafeIsg());
  }
}

}  // namespace
}  // namespace slipnav::validation

namespace slipnav::validation {
namespace {

// The compound-slope (g, gm, h, hm) and three-wheel (k, l) runs with the engine's wheels made
// unequal, every one 1 mm above or below the description the model is given (the signs in two
// patterns, one per run, alternating): wherever the engine slides, the contact-set margin — the
// nominal robot at the engine's pose, its wheels' loads decided by the statics of compliant
// contacts (slip/wheel_loads.h), not told of the millimetre — is at most 0.05 by then (no missed
// warning).
TEST(Validation, UnequalWheelsMissNoWarning) {
  const size_t cs = VariantIndex("contact_set");
  const std::array<std::array<double, 4>, 2> patterns = {{{0.001, -0.001, -0.001, 0.001}, {-0.001, 0.001, 0.001, -0.001}}};
  int slid = 0, k = 0;
  for (const char* id : {"g-F0", "g-F30", "gm-F0", "gm-F30", "h-F0", "h-F30", "hm-F0", "hm-F30", "k-F0", "k-F30",
                         "l-F0", "l-F30"}) {
    const auto& dz = patterns[k++ % 2];
    Protocol p = FindProtocol(id);
    p.experiment.wheel_dz_m = dz;
    SCOPED_TRACE(std::string(id) + (dz[0] > 0 ? " +--+" : " -++-"));
    const RunResult r = RunProtocol(p);
    if (!r.sim.onset) continue;
    ++slid;
    const double isg = r.variants[cs].results[*r.sim.onset].SafeIsg();
    EXPECT_LE(isg, 0.05) << "a missed warning: margin " << isg << " when the engine slides";
  }
  EXPECT_GE(slid, 8);
}

}  // namespace
}  // namespace slipnav::validation

namespace slipnav::validation {
namespace {

// The statics of compliant contacts (docs/contact-margin.md G9) against the engine's own wheel
// loads: on compound-slope and three-wheel runs with the wheels 1 mm off the description, given
// the wheels' true heights at the engine's pose and the engine's contact stiffness, at every
// sample before the onset where the engine's robot is at rest (its wheels' loads along the chassis
// normal sum to its weight within 0.5 %; elsewhere it rocks on a diagonal pair, which no static
// model describes), the loads agree with the engine's to 2 % of the weight (RMS), and the wheels
// that carry load (more than 0.5 % of it) are the engine's in 98 % of the samples — at least as
// often as a 1 mm distance rule names them.
TEST(Validation, CompliantStaticsGiveTheEnginesWheelLoads) {
  const std::array<std::array<double, 4>, 2> patterns = {{{0.001, -0.001, -0.001, 0.001}, {-0.001, 0.001, 0.001, -0.001}}};
  int k = 0;
  for (const char* id : {"g-F0", "h-F0", "gm-F0", "k-F0", "l-F0"}) {
    SCOPED_TRACE(id);
    Protocol p = FindProtocol(id);
    p.experiment.wheel_dz_m = patterns[k++ % 2];
    const SimRun run = Simulate(p.experiment);
    ASSERT_TRUE(run.onset.has_value());
    double sum_sq = 0.0;
    int n = 0, statics_agree = 0, distance_agree = 0;
    for (size_t i = 400; i < *run.onset; i += 200) {
      const SimSample& s = run.samples[i];
      const slip::ChassisSupportInput in = EngineChassisSupport(ModelInput(p, s, Variants()[0]), s.wheel_gap_m);
      const Eigen::Vector3d z_C = (Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(s.robot.pitch_rad, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(s.robot.roll_rad, Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix()
                                      .col(2);
      const slip::ChassisSupport support = slip::SupportingWheels(in);
      ASSERT_TRUE(support.nominal) << "sample " << i;
      const double weight = -in.force_N.z();
      std::array<double, 4> engine{};
      for (int w = 0; w < 4; ++w) engine[w] = s.wheel_force_W[w].dot(z_C);
      if (std::abs(engine[0] + engine[1] + engine[2] + engine[3] - weight) > 0.005 * weight) continue;
      bool statics_same = true, distance_same = true;
      for (int w = 0; w < 4; ++w) {
        sum_sq += std::pow(support.nominal->load_N[w] - engine[w], 2) / (weight * weight);
        const bool loaded = engine[w] > 0.005 * weight;
        statics_same &= (support.nominal->load_N[w] > 0.005 * weight) == loaded;
        distance_same &= (s.wheel_gap_m[w] < 0.001) == loaded;
      }
      ++n;
      statics_agree += statics_same;
      distance_agree += distance_same;
    }
    ASSERT_GT(n, 25);
    EXPECT_LT(std::sqrt(sum_sq / (4.0 * n)), 0.02);
    EXPECT_GE(statics_agree, 0.98 * n);
    EXPECT_GE(statics_agree, distance_agree);
    std::printf("%s: loads within %.2f %% of the weight (RMS); loaded wheels as the engine's in %d of %d samples (%d by the 1 mm rule)\n",
                id, 100.0 * std::sqrt(sum_sq / (4.0 * n)), statics_agree, n, distance_agree);
  }
}

}  // namespace
}  // namespace slipnav::validation
