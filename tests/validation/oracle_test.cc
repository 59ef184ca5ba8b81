// The validation harness itself, on a reduced set of short runs: the single-surface oracle
// (spec §12.1) in MuJoCo, and one two-surface run whose statics the engine and the core share.

#include <gtest/gtest.h>

#include "compare.h"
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
  // Before the onset the engine's contact forces are the single-plane statics (spec I4):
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
