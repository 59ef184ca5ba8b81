// Seeded random sweep over every case, status and option (≥ 10^6 configurations): no NaN
// or inf anywhere, Is in [0, 1], statuses consistent with the fields they fill (§7.9, §8.4, §9.3),
// the z and moment equations satisfied by every four-wheel ok result.
//
// SLIPNAV_SWEEP_SEED and SLIPNAV_SWEEP_COUNT override the seed (default 20251213) and the count
// (default 1000000). A failure prints the configuration as `slipnav score` reads it.

#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>

#include "slipnav/slip/io/score_json.h"
#include "test_util.h"

namespace slipnav::slip {
namespace {

using testing::Deg;

uint64_t EnvOr(const char* name, uint64_t def) {
  const char* v = std::getenv(name);
  return v ? std::strtoull(v, nullptr, 10) : def;
}

bool two_wheel_case(const SlipInput& in) { return in.contact_case == ContactCase::kTwoWheel; }

SlipInput RandomConfig(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const int kind = static_cast<int>(u01(rng) * 10);
  const ContactCase cc = static_cast<ContactCase>(std::min(4, static_cast<int>(u01(rng) * 5)));
  SlipInput in;
  if (kind < 4 && cc != ContactCase::kTwoWheel) {
    in = testing::PlausibleRandom(rng, cc, u01(rng) < 0.7, u01(rng) < 0.3);
  } else {
    in.contact_case = cc;
    const double range = kind < 8 ? 45.0 : 89.9;
    in.robot_attitude = {Deg(range * u(rng)), Deg(range * u(rng))};
    for (auto& s : in.surfaces) {
      s.attitude = {Deg(range * u(rng)), Deg(range * u(rng))};
      s.mu_s = std::pow(10.0, -2.0 + 3.0 * u01(rng));
    }
    in.ee.force_N = u01(rng) < 0.3 ? 0.0 : 500.0 * u01(rng) * u01(rng);
    in.arm.theta1_rad = Deg(360.0 * u(rng));
    in.arm.d2_m = in.robot.arm_d2c_m + 0.3 * u(rng);
  }
  // Special values: level surfaces, level robot, equal surfaces, steps.
  const double special = u01(rng);
  if (special < 0.05) in.surfaces[0].attitude = {0.0, 0.0};
  else if (special < 0.10) in.surfaces[1].attitude = {0.0, 0.0};
  else if (special < 0.13) in.surfaces[0].attitude = in.surfaces[1].attitude = {0.0, 0.0};
  else if (special < 0.16) in.robot_attitude = {0.0, 0.0};
  else if (special < 0.20) in.surfaces[1].attitude = in.surfaces[0].attitude;
  else if (special < 0.22) in.surfaces[0].attitude.roll_rad = Deg(0.5 * u(rng));
  // Robots other than Lazaro.
  if (u01(rng) < 0.2) {
    RobotModel& r = in.robot;
    r.weight_N = std::pow(10.0, 1.0 + 2.0 * u01(rng));
    r.x_front_m = 0.05 + u01(rng);
    r.x_rear_m = 0.05 + u01(rng);
    r.track_m = 0.05 + u01(rng);
    r.wheel_radius_m = 0.4 * u01(rng);
    r.arm_a1_m = 0.05 + u01(rng);
    r.cog = {0.2 * u(rng), 0.2 * u(rng), u(rng), 0.5 * u01(rng), 0.2 * u(rng)};
  }
  in.ee.surface = u01(rng) < 0.5 ? 1 : 2;
  in.two_wheel = {static_cast<SupportPair>(std::min(3, static_cast<int>(u01(rng) * 4))), u01(rng) < 0.5 ? 1 : 2};
  SlipOptions& o = in.options;
  o.combine = u01(rng) < 0.5 ? CombineMode::kSum : CombineMode::kLoad;
  o.rule4 = u01(rng) < 0.8 ? Rule4Mode::kConditional : Rule4Mode::kAlways;
  o.horizontal_tol_rad = u01(rng) < 0.8 ? Deg(1.0) : Deg(10.0 * u01(rng));
  if (u01(rng) < 0.1) o.delta_override_rad = std::array<double, 2>{Deg(720 * u(rng)), Deg(720 * u(rng))};
  o.literal_signs = u01(rng) < 0.1;
  // Degenerate geometry on purpose: the blind line of I12 (four wheels, paper's sum), and the end
  // effector over the support line (two wheels).
  const double degenerate = u01(rng);
  if (degenerate < 0.01 && !two_wheel_case(in)) {
    const double alpha = Deg(30 * u(rng));
    in.surfaces[0].attitude = in.surfaces[1].attitude = in.robot_attitude = {alpha, std::atan(std::sin(alpha))};
    in.ee.force_N = 0.0;
    o.combine = CombineMode::kSum;
    o.delta_override_rad.reset();
  } else if (degenerate < 0.02 && two_wheel_case(in) && in.robot.x_rear_m < in.robot.arm_a1_m) {
    in.two_wheel.pair = SupportPair::kRear;
    in.robot_attitude = in.surfaces[in.ee.surface - 1].attitude;
    in.arm.theta1_rad = std::acos(-in.robot.x_rear_m / in.robot.arm_a1_m);
    in.arm.d2_m = in.robot.arm_d2c_m;
  }
  return in;
}

// Returns an empty string when the result is consistent, else what is wrong.
std::string Check(const SlipInput& in, const SlipResult& r) {
  auto finite = [](const std::optional<double>& x) { return !x || std::isfinite(*x); };
  for (const auto* f : {&r.delta1_rad, &r.delta2_rad, &r.F5_N, &r.mu1, &r.mu2, &r.N_s1, &r.N_s2, &r.N_s1_lim,
                        &r.N_s2_lim, &r.Is1_raw, &r.Is2_raw, &r.Is1, &r.Is2, &r.Isg})
    if (!finite(*f)) return "non-finite primary field";
  if (r.F5_C && !r.F5_C->allFinite()) return "non-finite F5_c";
  const bool two = in.contact_case == ContactCase::kTwoWheel;
  if (r.status == SlipStatus::kInvalidInput) return "unexpected invalid_input: " + r.problems.front();
  if (!r.problems.empty()) return "problems on a valid input";
  if (two != r.two_wheel.has_value() || two == r.four_wheel.has_value()) return "wrong diagnostics block";
  if (!two && !r.delta_rule) return "four-wheel result without a delta rule";
  if (two && r.delta_rule) return "two-wheel result with a delta rule";
  if (r.ok() != r.Isg.has_value()) return "Isg defined iff ok violated";
  if (!r.ok()) {
    if (r.friction_reversed || r.beyond_limit) return "flags on a failure";
    for (const auto* f : {&r.mu1, &r.mu2, &r.N_s1, &r.N_s2, &r.N_s1_lim, &r.N_s2_lim, &r.Is1_raw, &r.Is2_raw, &r.Is1, &r.Is2})
      if (f->has_value()) return "index field defined on a failure";
    return "";
  }
  double min_is = 2.0;
  bool beyond = false;
  for (int s = 0; s < 2; ++s) {
    const auto& Is = s ? r.Is2 : r.Is1;
    const auto& raw = s ? r.Is2_raw : r.Is1_raw;
    const auto& mu = s ? r.mu2 : r.mu1;
    if (Is.has_value() != raw.has_value() || Is.has_value() != mu.has_value()) return "partial surface fields";
    if (!Is) continue;
    if (*Is < 0.0 || *Is > 1.0) return "Is out of [0, 1]";
    if (*Is != std::clamp(*raw, 0.0, 1.0)) return "Is != clamp(Is_raw)";
    if (*mu < 0.0) return "negative mu";
    min_is = std::min(min_is, *Is);
    beyond |= *raw < 0.0;
  }
  if (*r.Isg != min_is) return "Isg != min(Is1, Is2)";
  if (beyond != r.beyond_limit) return "beyond_limit inconsistent";
  if (two) {
    if (r.friction_reversed) return "two-wheel reversal";
    if (*r.F5_N < 0.0) return "ok with F5 < 0";
    return "";
  }
  if (!r.Is1 || !r.Is2) return "four-wheel ok without both indices";
  if (*r.N_s1 <= 0.0 || *r.N_s2 <= 0.0) return "non-positive normal sum";
  const auto& d = *r.four_wheel;
  const double scale = (in.robot.weight_N + in.ee.force_N) * (1.0 + *r.N_s1 / in.robot.weight_N + *r.N_s2 / in.robot.weight_N);
  const auto& res = *d.residuals;
  for (double x : res)
    if (!std::isfinite(x)) return "non-finite residual";
  if (std::abs(res[2]) > 1e-8 * scale) return "z equation residual " + std::to_string(res[2]);
  if (std::abs(res[3]) > 1e-8 * scale * std::abs(d.p)) return "moment residual " + std::to_string(res[3]);
  const auto& w = *d.combine_weights;
  if (std::abs(w[0] * res[0] + w[1] * res[1]) > 1e-7 * scale) return "combined x/y residual";
  return "";
}

TEST(RandomSweep, NoNaNBoundsAndStatusConsistency) {
  const uint64_t seed = EnvOr("SLIPNAV_SWEEP_SEED", 20251213);
  const uint64_t count = EnvOr("SLIPNAV_SWEEP_COUNT", 1000000);
  std::mt19937_64 rng(seed);
  std::map<std::string, long> statuses;
  int failures = 0;
  for (uint64_t n = 0; n < count && failures < 10; ++n) {
    const SlipInput in = RandomConfig(rng);
    const SlipResult r = EvaluateSlip(in);
    ++statuses[std::string(ToString(in.contact_case)) + "/" + std::string(ToString(r.status))];
    const std::string problem = Check(in, r);
    if (!problem.empty()) {
      ++failures;
      ADD_FAILURE() << "configuration " << n << " (seed " << seed << "): " << problem << "\n" << testing::Replay(in);
    }
    // Every 500th configuration also goes through the JSON interface.
    if (n % 500 == 0) {
      bool valid = false;
      const auto j = nlohmann::json::parse(io::ScoreJson(io::ConfigToJson(in), io::ParseOptions{}, &valid));
      EXPECT_TRUE(valid) << testing::Replay(in);
      EXPECT_EQ(j["status"], std::string(ToString(r.status))) << testing::Replay(in);
      if (r.ok()) {
        EXPECT_NEAR(j["Isg"].get<double>(), *r.Isg, 1e-9) << testing::Replay(in);
      }
    }
  }
  std::string summary;
  for (const auto& [k, v] : statuses) summary += "  " + k + ": " + std::to_string(v) + "\n";
  std::printf("%llu configurations, seed %llu:\n%s", static_cast<unsigned long long>(count),
              static_cast<unsigned long long>(seed), summary.c_str());
  // The sweep must reach every status of the four- and two-wheel models.
  for (const char* s : {"front/ok", "front/lift_off", "front/degenerate", "front/no_real_root", "lateral/ok",
                        "rear/ok", "left/ok", "two_wheel/ok", "two_wheel/ee_tension", "two_wheel/lift_off", "two_wheel/degenerate"})
    EXPECT_GT(statuses[s], 0) << s;
  if (count >= 1000000) {
    for (const char* s : {"front/no_admissible_root", "front/limit_invalid"})
      EXPECT_GT(statuses[s] + statuses[std::string("lateral/") + (s + 6)] + statuses[std::string("left/") + (s + 6)] +
                    statuses[std::string("rear/") + (s + 6)],
                0)
          << s;
  }
}

}  // namespace
}  // namespace slipnav::slip
