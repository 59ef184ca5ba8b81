// The JSON interface of slip-model.md §13: the worked examples of §13.1 compared as §13.2 prescribes, the
// validation of §9.1 (one test per kind of bad input), the fill pattern of §9.3, and round trips.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "slipnav/slip/io/score_json.h"
#include "test_util.h"

namespace slipnav::slip {
namespace {

using nlohmann::json;

json Score(const std::string& text, bool* valid = nullptr) {
  return json::parse(io::ScoreJson(text, io::ParseOptions{}, valid));
}

// §13.2: do two results agree?
::testing::AssertionResult Agree(const json& got, const json& exp) {
  if (got["status"] != exp["status"]) return ::testing::AssertionFailure() << "status " << got["status"];
  std::multiset<std::string> fg, fe;
  for (const auto& f : got["flags"]) fg.insert(f.get<std::string>());
  for (const auto& f : exp["flags"]) fe.insert(f.get<std::string>());
  if (fg != fe) return ::testing::AssertionFailure() << "flags " << got["flags"];
  if (got["delta_rule"] != exp["delta_rule"]) return ::testing::AssertionFailure() << "delta_rule " << got["delta_rule"];
  for (const char* k : {"Is1", "Is2", "Isg", "Is1_raw", "Is2_raw", "mu1", "mu2", "N_s1", "N_s2", "N_s1_lim", "N_s2_lim", "F5"}) {
    if (got[k].is_null() != exp[k].is_null()) return ::testing::AssertionFailure() << k << " null mismatch";
    if (exp[k].is_null()) continue;
    const double x = got[k], y = exp[k];
    if (std::abs(x - y) > 1e-9 + 1e-7 * std::max(std::abs(x), std::abs(y)))
      return ::testing::AssertionFailure() << k << ": " << x << " vs " << y;
  }
  for (const char* k : {"delta1_deg", "delta2_deg"}) {
    if (got[k].is_null() != exp[k].is_null()) return ::testing::AssertionFailure() << k << " null mismatch";
    if (exp[k].is_null()) continue;
    const double d0 = std::fmod(std::abs(got[k].get<double>() - exp[k].get<double>()), 360.0);
    if (std::min(d0, 360.0 - d0) > 1e-9 + 1e-7 * 180) return ::testing::AssertionFailure() << k << " " << got[k];
  }
  return ::testing::AssertionSuccess();
}

TEST(ScoreJson, WorkedExamplesOfTheSpec) {
  std::ifstream f(SLIPNAV_TEST_DATA_DIR "/spec_worked_examples.json");
  ASSERT_TRUE(f) << "missing tests/data/spec_worked_examples.json";
  const json set = json::parse(f);
  ASSERT_EQ(set["cases"].size(), 2u);
  for (const auto& c : set["cases"]) {
    bool valid = false;
    const json got = Score(c["input"].dump(), &valid);
    EXPECT_TRUE(valid);
    EXPECT_TRUE(Agree(got, c["expected"])) << c["id"] << "\n" << got.dump(1);
    EXPECT_EQ(got["case"], "front");
  }
}

TEST(ScoreJson, ComparatorRejectsADifferentResult) {
  // The §13.2 comparison itself must be able to fail.
  json a = {{"status", "ok"}, {"flags", json::array()}, {"delta_rule", "similar"}, {"delta1_deg", 180.0},
            {"delta2_deg", -179.99999}};
  for (const char* k : {"Is1", "Is2", "Isg", "Is1_raw", "Is2_raw", "mu1", "mu2", "N_s1", "N_s2", "N_s1_lim", "N_s2_lim", "F5"})
    a[k] = 0.5;
  json b = a;
  b["delta2_deg"] = 180.0;
  EXPECT_TRUE(Agree(a, b));  // the angle cut: 180 and −179.99999 agree
  b["Is1"] = 0.5 + 1e-6;
  EXPECT_FALSE(Agree(a, b));
  b = a;
  b["flags"] = {"beyond_limit"};
  EXPECT_FALSE(Agree(a, b));
}

const std::string kBase =
    R"({"s1":{"roll_deg":5,"pitch_deg":2,"mu_s":0.6},"s2":{"roll_deg":8,"pitch_deg":3,"mu_s":0.6},"robot_pose":{"roll_deg":6,"pitch_deg":2}})";

// Returns the result of kBase with `patch` merged in (RFC 7386 merge patch).
json WithPatch(const json& patch, bool* valid = nullptr) {
  json cfg = json::parse(kBase);
  cfg.merge_patch(patch);
  return Score(cfg.dump(), valid);
}

void ExpectInvalid(const json& r, const std::string& field_fragment) {
  EXPECT_EQ(r["status"], "invalid_input") << r.dump();
  ASSERT_FALSE(r["problems"].empty());
  bool named = false;
  for (const auto& p : r["problems"]) named |= p.get<std::string>().find(field_fragment) != std::string::npos;
  EXPECT_TRUE(named) << "no problem names '" << field_fragment << "': " << r["problems"].dump();
  for (const char* k : {"Isg", "Is1", "mu1", "N_s1", "delta_rule", "delta1_deg", "F5"}) EXPECT_TRUE(r[k].is_null()) << k;
  EXPECT_FALSE(r.contains("process"));  // primary fields only
}

TEST(ScoreJsonBadInput, MalformedJson) {
  bool valid = true;
  const json r = Score(R"({"s1": {"mu_s": 0.5,})", &valid);
  EXPECT_FALSE(valid);
  ExpectInvalid(r, "malformed JSON");
  EXPECT_TRUE(r["case"].is_null());
}

TEST(ScoreJsonBadInput, NotAnObject) {
  const json r = Score("[1, 2, 3]");
  ExpectInvalid(r, "must be a JSON object");
  EXPECT_TRUE(r["case"].is_null());
}

TEST(ScoreJsonBadInput, UnknownKeys) {
  ExpectInvalid(WithPatch({{"robot_pose", {{"rol_deg", 3}}}}), "robot_pose.rol_deg");
  ExpectInvalid(WithPatch({{"colour", "red"}}), "colour");
  // The format's own rule (slip-model.md §9.1) ignores them, on request.
  io::ParseOptions lenient;
  lenient.reject_unknown_keys = false;
  json cfg = json::parse(kBase);
  cfg["colour"] = "red";
  EXPECT_EQ(json::parse(io::ScoreJson(cfg.dump(), lenient))["status"], "ok");
}

TEST(ScoreJsonBadInput, MissingRequiredKeys) {
  ExpectInvalid(Score(R"({"s2":{"mu_s":0.5}})"), "s1");
  ExpectInvalid(Score(R"({"s1":{"roll_deg":3},"s2":{"mu_s":0.5}})"), "s1.mu_s");
  ExpectInvalid(Score(R"({"s1":{"mu_s":0.5},"s2":null})"), "s2");
}

TEST(ScoreJsonBadInput, WrongTypes) {
  ExpectInvalid(WithPatch({{"s1", {{"roll_deg", "10"}}}}), "s1.roll_deg");
  ExpectInvalid(WithPatch({{"robot", {{"W", true}}}}), "robot.W");
  ExpectInvalid(WithPatch({{"arm", 5}}), "arm");
  ExpectInvalid(WithPatch({{"options", {{"literal_signs", 1}}}}), "options.literal_signs");
  ExpectInvalid(WithPatch({{"case", 3}}), "case");
  ExpectInvalid(WithPatch({{"case", "Front"}}), "case");  // exact, case-sensitive
  ExpectInvalid(WithPatch({{"case", "two_wheel"}, {"two_wheel", {{"support", "diagonal"}}}}), "two_wheel.support");
  ExpectInvalid(WithPatch({{"options", {{"rule4", "sometimes"}}}}), "options.rule4");
  ExpectInvalid(WithPatch({{"options", {{"combine", "max"}}}}), "options.combine");
  ExpectInvalid(WithPatch({{"options", {{"delta_override_deg", {1.0}}}}}), "options.delta_override_deg");
  ExpectInvalid(WithPatch({{"options", {{"delta_override_deg", {1.0, "x"}}}}}), "options.delta_override_deg");
}

TEST(ScoreJsonBadInput, AnglesOutOfRange) {
  ExpectInvalid(WithPatch({{"s1", {{"roll_deg", 90.0}}}}), "s1.roll_deg");
  ExpectInvalid(WithPatch({{"s2", {{"pitch_deg", -95.0}}}}), "s2.pitch_deg");
  ExpectInvalid(WithPatch({{"robot_pose", {{"roll_deg", 90}}}}), "robot_pose.roll_deg");
  EXPECT_EQ(WithPatch({{"s1", {{"roll_deg", 89.9}}}})["status"] == "invalid_input", false);
  ExpectInvalid(WithPatch({{"options", {{"horizontal_tol_deg", -1}}}}), "options.horizontal_tol_deg");
}

TEST(ScoreJsonBadInput, NonPositiveFrictionAndWeight) {
  ExpectInvalid(WithPatch({{"s1", {{"mu_s", 0.0}}}}), "s1.mu_s");
  ExpectInvalid(WithPatch({{"s2", {{"mu_s", -0.4}}}}), "s2.mu_s");
  ExpectInvalid(WithPatch({{"robot", {{"W", 0.0}}}}), "robot.W");
  ExpectInvalid(WithPatch({{"robot", {{"y_t", -1.0}}}}), "robot.y_t");
  ExpectInvalid(WithPatch({{"robot", {{"R_c", -1.0}}}}), "robot.R_c");
  ExpectInvalid(WithPatch({{"ee", {{"Fs", -5.0}}}}), "ee.Fs");
  ExpectInvalid(WithPatch({{"ee", {{"surface", 3}}}}), "ee.surface");
  ExpectInvalid(WithPatch({{"case", "two_wheel"}, {"two_wheel", {{"surface", 0}}}}), "two_wheel.surface");
}

TEST(ScoreJsonBadInput, NonFiniteNumbers) {
  // JSON has no NaN; an overflowing literal is not a finite number.
  ExpectInvalid(Score(R"({"s1":{"mu_s":1e999},"s2":{"mu_s":0.5}})"), "1e999");
}

TEST(ScoreJsonBadInput, EveryProblemIsListed) {
  const json r = WithPatch({{"s1", {{"mu_s", 0}}}, {"robot", {{"W", -1}}}, {"ee", {{"surface", 7}}}});
  EXPECT_EQ(r["problems"].size(), 3u) << r["problems"];
}

TEST(ScoreJson, TwoWheelBlockIgnoredByFourWheelCases) {
  EXPECT_EQ(WithPatch({{"two_wheel", {{"support", "nonsense"}}}})["status"], "ok");
}

TEST(ScoreJson, DefaultsAndEcho) {
  const json r = Score(R"({"s1":{"mu_s":0.5},"s2":{"mu_s":0.5}})");
  EXPECT_EQ(r["case"], "front");
  EXPECT_EQ(r["status"], "ok");
  EXPECT_EQ(r["delta_rule"], "all_level");
  EXPECT_EQ(r["Isg"], 1.0);
  EXPECT_EQ(WithPatch({{"case", "right"}})["case"], "right");  // echoed as given
  EXPECT_EQ(WithPatch({{"case", "lateral"}})["Isg"], WithPatch({{"case", "right"}})["Isg"]);
}

// §9.3: every key is present, filled or null as the table says, for each status.
TEST(ScoreJson, FillPatternOfEveryStatus) {
  const std::vector<std::string> primary = {"case", "status", "flags", "problems", "delta_rule", "delta1_deg",
                                            "delta2_deg", "F5", "F5_c", "mu1", "mu2", "N_s1", "N_s2", "N_s1_lim",
                                            "N_s2_lim", "Is1_raw", "Is2_raw", "Is1", "Is2", "Isg"};
  const std::vector<std::string> four = {"W_c", "cog", "ee_pos", "p", "q", "m", "n", "o", "load_z_s2", "load_z_s1",
                                         "dx_s2_pair", "dx_s1_pair", "delta_diag", "lift_off", "combine_weights",
                                         "process", "quadratic", "limit_den", "residual_x", "residual_y",
                                         "residual_z", "residual_M"};
  const std::vector<std::string> two = {"support", "support_surface", "W_c", "cog", "ee_pos", "dx_pair",
                                        "F5_num", "F5_den", "F_pair_c", "F_pair_s"};
  auto has_all = [](const json& r, const std::vector<std::string>& keys) {
    for (const auto& k : keys)
      if (!r.contains(k)) return k;
    return std::string();
  };
  // ok, four wheels
  json r = WithPatch(json::object());
  EXPECT_EQ(has_all(r, primary), "");
  EXPECT_EQ(has_all(r, four), "");
  EXPECT_FALSE(r["residual_x"].is_null());
  EXPECT_TRUE(r["lift_off"].is_null());
  EXPECT_TRUE(r["dx_s2_pair"].is_number());  // front
  // lateral: no Δx
  r = WithPatch({{"case", "lateral"}});
  EXPECT_TRUE(r["dx_s2_pair"].is_null());
  // lift_off, four wheels
  r = WithPatch({{"ee", {{"Fs", 900}}}, {"arm", {{"d2", -282.5}}}});
  ASSERT_EQ(r["status"], "lift_off");
  EXPECT_EQ(has_all(r, four), "");
  EXPECT_TRUE(r["process"].is_null() && r["quadratic"].is_null() && r["combine_weights"].is_null());
  EXPECT_EQ(r["lift_off"], json::array({"s2_pair"}));
  EXPECT_FALSE(r["delta_rule"].is_null());
  EXPECT_FALSE(r["F5"].is_null());
  EXPECT_TRUE(r["Isg"].is_null() && r["residual_x"].is_null() && r["limit_den"].is_null());
  EXPECT_EQ(r["flags"], json::array());
  // override: rule tag and no delta_diag
  r = WithPatch({{"options", {{"delta_override_deg", {370.0, -10.0}}}}});
  EXPECT_EQ(r["delta_rule"], "override");
  EXPECT_TRUE(r["delta_diag"].is_null());
  const double d1 = r["delta1_deg"];
  EXPECT_TRUE(std::abs(d1 - 10.0) < 1e-9 || std::abs(std::abs(d1) - 170.0) < 1e-9) << d1;
  // two wheels ok: the support surface's fields only
  r = WithPatch({{"case", "two_wheel"}, {"two_wheel", {{"support", "rear"}, {"surface", 2}}}, {"ee", {{"surface", 2}}}});
  ASSERT_EQ(r["status"], "ok") << r.dump();
  EXPECT_EQ(has_all(r, primary), "");
  EXPECT_EQ(has_all(r, two), "");
  EXPECT_FALSE(r.contains("process"));
  EXPECT_TRUE(r["delta_rule"].is_null());
  EXPECT_TRUE(r["mu1"].is_null() && r["Is1"].is_null() && r["delta1_deg"].is_null());
  EXPECT_FALSE(r["mu2"].is_null() || r["Is2"].is_null() || r["delta2_deg"].is_null());
  EXPECT_EQ(r["N_s2"], r["N_s2_lim"]);
  // two wheels, ee_tension
  r = WithPatch({{"case", "two_wheel"}, {"arm", {{"theta1_deg", 180}}}});
  ASSERT_EQ(r["status"], "ee_tension");
  EXPECT_LT(r["F5"].get<double>(), 0.0);
  EXPECT_TRUE(r["F_pair_c"].is_null());
  EXPECT_TRUE(r["Isg"].is_null());
}

// ConfigToJson writes what ParseConfig reads back to the same evaluation.
TEST(ScoreJson, ConfigRoundTrip) {
  std::mt19937_64 rng(61);
  for (int n = 0; n < 500; ++n) {
    SlipInput in = testing::PlausibleRandom(rng, static_cast<ContactCase>(n % 4));
    if (n % 5 == 0) in.options.delta_override_rad = std::array<double, 2>{0.3, -2.0};
    if (n % 7 == 0) in.options.combine = CombineMode::kLoad;
    const io::ParsedConfig p = io::ParseConfig(io::ConfigToJson(in));
    ASSERT_TRUE(p.problems.empty()) << p.problems.front();
    const SlipResult a = EvaluateSlip(in), b = EvaluateSlip(p.input);
    ASSERT_EQ(a.status, b.status);
    if (a.ok()) {
      EXPECT_NEAR(*a.Isg, *b.Isg, 1e-12);
    }
  }
}

}  // namespace
}  // namespace slipnav::slip
