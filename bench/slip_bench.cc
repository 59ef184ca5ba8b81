// Isg evaluations per second (Google Benchmark), for each contact case:
//  - Hoisted: a SlipEvaluator with robot, surfaces and options fixed (what a planner reuses),
//    the robot attitude and end-effector force varying; without diagnostics (the planner's path) and with;
//    the same with the mechanics model (DeltaModel::kMechanics) in place of the paper's rules;
//  - OneShot: EvaluateSlip() on a full configuration, everything recomputed;
//  - ScoreJsonLine: the `slipnav score --batch` path, parse + evaluate + serialise one line;
//  - ContactMargin: the general contact-set margin (contact_margin.h) on the same states as contact
//    sets (four wheels split as the case says, three wheels with the front left one lifted): by the
//    interior-point iteration alone, with the KKT polish (the default), and along a motion, each
//    state started from the previous one.
// Run: cmake --workflow --preset bench && build/bench/bench/slip_bench

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "slipnav/slip/contact_margin.h"
#include "slipnav/slip/io/score_json.h"
#include "slipnav/slip/slip_index.h"

namespace {

using namespace slipnav::slip;

SlipInput Scene(ContactCase cc) {
  SlipInput in;
  in.contact_case = cc;
  // A front/rear crossing over a 12° ramp, or a lateral one over a 10° side slope (slip-model.md §9.1 geometry).
  const bool longitudinal = cc == ContactCase::kFront || cc == ContactCase::kRear || cc == ContactCase::kTwoWheel;
  in.surfaces = longitudinal ? std::array<Surface, 2>{Surface{{DegToRad(2.0), DegToRad(-3.0)}, 0.6},
                                                      Surface{{DegToRad(2.5), DegToRad(9.0)}, 0.5}}
                             : std::array<Surface, 2>{Surface{{DegToRad(3.0), DegToRad(1.0)}, 0.6},
                                                      Surface{{DegToRad(-7.0), DegToRad(1.5)}, 0.5}};
  in.two_wheel = {SupportPair::kRear, 1};
  in.arm = {DegToRad(20.0), -0.2925};
  return in;
}

std::vector<SlipState> Poses(const SlipInput& in, size_t n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  std::vector<SlipState> v(n);
  const Attitude mid{0.5 * (in.surfaces[0].attitude.roll_rad + in.surfaces[1].attitude.roll_rad),
                     0.5 * (in.surfaces[0].attitude.pitch_rad + in.surfaces[1].attitude.pitch_rad)};
  for (auto& s : v) {
    s.robot_attitude = {mid.roll_rad + DegToRad(3.0 * u(rng)), mid.pitch_rad + DegToRad(3.0 * u(rng))};
    s.arm = in.arm;  // the pose varies; the arm stays as the planner set it
    s.ee_force_N = in.contact_case == ContactCase::kTwoWheel ? 0.0 : 20.0 * u01(rng);
  }
  return v;
}

void Hoisted(benchmark::State& st, ContactCase cc, bool diagnostics, DeltaModel model = DeltaModel::kRules) {
  SlipInput in = Scene(cc);
  in.options.delta_model = model;
  const SlipEvaluator evaluator(in, diagnostics);
  const std::vector<SlipState> poses = Poses(in, 1024);
  SlipResult out;
  size_t i = 0, ok = 0;
  for (auto _ : st) {
    evaluator.Evaluate(poses[i++ & 1023], &out);
    benchmark::DoNotOptimize(out.Isg);
    ok += out.ok();
  }
  st.SetItemsProcessed(st.iterations());
  st.counters["ok_fraction"] = static_cast<double>(ok) / static_cast<double>(st.iterations());
}

// The planner's path: indices only.
void BM_Hoisted(benchmark::State& st, ContactCase cc) { Hoisted(st, cc, false); }
// The mechanics model (δ from the static balance) on the same states, beside the paper's.
void BM_HoistedMechanics(benchmark::State& st, ContactCase cc) { Hoisted(st, cc, false, DeltaModel::kMechanics); }
// The same with every diagnostic of slip-model.md §9.3 filled.
void BM_HoistedDiagnostics(benchmark::State& st, ContactCase cc) { Hoisted(st, cc, true); }

void BM_OneShot(benchmark::State& st, ContactCase cc) {
  SlipInput in = Scene(cc);
  const std::vector<SlipState> poses = Poses(in, 1024);
  size_t i = 0;
  for (auto _ : st) {
    const SlipState& s = poses[i++ & 1023];
    in.robot_attitude = s.robot_attitude;
    in.arm.theta1_rad = DegToRad(static_cast<double>(i & 63));  // everything varies here
    in.ee.force_N = s.ee_force_N;
    const SlipResult r = EvaluateSlip(in);
    benchmark::DoNotOptimize(r.Isg);
  }
  st.SetItemsProcessed(st.iterations());
}

// How the contact-set margin is solved: the interior-point iteration alone (the reference), with
// the KKT polish (the default), or started from the previous state along a motion.
enum class MarginSolve { kInteriorPoint, kPolish, kAlongAMotion };

void BM_ContactMargin(benchmark::State& st, ContactCase cc, bool lift_front_left, MarginSolve solve) {
  SlipInput in = Scene(cc);
  std::vector<SlipState> poses = Poses(in, 256);
  if (solve == MarginSolve::kAlongAMotion) {
    // A motion over the crossing: 1° of roll and pitch over 256 states (the motion validator's
    // 1 cm steps over a 2.56 m motion), the end-effector force steady, ending where it starts.
    for (size_t i = 0; i < poses.size(); ++i) {
      const double t = 2.0 * 3.141592653589793 * static_cast<double>(i) / static_cast<double>(poses.size());
      poses[i].robot_attitude = {poses[0].robot_attitude.roll_rad + DegToRad(1.0) * std::sin(t),
                                 poses[0].robot_attitude.pitch_rad + DegToRad(1.0) * (1.0 - std::cos(t))};
      poses[i].ee_force_N = poses[0].ee_force_N;
    }
  }
  std::vector<ContactMarginInput> sets;
  for (const SlipState& s : poses) {
    in.robot_attitude = s.robot_attitude;
    in.ee.force_N = s.ee_force_N;
    RobotContactState rs = ContactStateOf(in);
    if (lift_front_left) rs.wheel_surface[0].reset();
    sets.push_back(RobotContacts(rs));
  }
  ContactMarginOptions opt;
  opt.polish = solve != MarginSolve::kInteriorPoint;
  size_t i = 0, ok = 0, steps = 0, polished = 0;
  ContactMarginResult prev = EvaluateContactMargin(sets[255], opt);
  for (auto _ : st) {
    ContactMarginResult r = EvaluateContactMargin(sets[i++ & 255], opt, solve == MarginSolve::kAlongAMotion ? &prev : nullptr);
    benchmark::DoNotOptimize(r.margin);
    ok += r.ok();
    polished += r.polished && r.outer_steps == 0;
    steps += static_cast<size_t>(r.newton_steps);
    if (solve == MarginSolve::kAlongAMotion) prev = std::move(r);
  }
  st.SetItemsProcessed(st.iterations());
  const double n = static_cast<double>(st.iterations());
  st.counters["ok_fraction"] = static_cast<double>(ok) / n;
  st.counters["newton_steps"] = static_cast<double>(steps) / n;
  st.counters["polish_alone"] = static_cast<double>(polished) / n;
}

void BM_ScoreJsonLine(benchmark::State& st) {
  SlipInput in = Scene(ContactCase::kFront);
  in.robot_attitude = {DegToRad(2.2), DegToRad(3.0)};
  const std::string line = io::ConfigToJson(in);
  const io::ParseOptions opt;
  for (auto _ : st) {
    std::string out = io::ScoreJson(line, opt);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations());
}

BENCHMARK_CAPTURE(BM_Hoisted, front, ContactCase::kFront);
BENCHMARK_CAPTURE(BM_Hoisted, lateral, ContactCase::kRight);
BENCHMARK_CAPTURE(BM_Hoisted, rear, ContactCase::kRear);
BENCHMARK_CAPTURE(BM_Hoisted, left, ContactCase::kLeft);
BENCHMARK_CAPTURE(BM_Hoisted, two_wheel, ContactCase::kTwoWheel);
BENCHMARK_CAPTURE(BM_HoistedMechanics, front, ContactCase::kFront);
BENCHMARK_CAPTURE(BM_HoistedMechanics, lateral, ContactCase::kRight);
BENCHMARK_CAPTURE(BM_HoistedMechanics, rear, ContactCase::kRear);
BENCHMARK_CAPTURE(BM_HoistedMechanics, left, ContactCase::kLeft);
BENCHMARK_CAPTURE(BM_HoistedDiagnostics, front, ContactCase::kFront);
BENCHMARK_CAPTURE(BM_HoistedDiagnostics, lateral, ContactCase::kRight);
BENCHMARK_CAPTURE(BM_HoistedDiagnostics, two_wheel, ContactCase::kTwoWheel);
BENCHMARK_CAPTURE(BM_OneShot, front, ContactCase::kFront);
BENCHMARK_CAPTURE(BM_OneShot, lateral, ContactCase::kRight);
BENCHMARK_CAPTURE(BM_OneShot, rear, ContactCase::kRear);
BENCHMARK_CAPTURE(BM_OneShot, left, ContactCase::kLeft);
BENCHMARK_CAPTURE(BM_OneShot, two_wheel, ContactCase::kTwoWheel);
BENCHMARK(BM_ScoreJsonLine);
BENCHMARK_CAPTURE(BM_ContactMargin, front_interior_point, ContactCase::kFront, false, MarginSolve::kInteriorPoint);
BENCHMARK_CAPTURE(BM_ContactMargin, front, ContactCase::kFront, false, MarginSolve::kPolish);
BENCHMARK_CAPTURE(BM_ContactMargin, front_along_a_motion, ContactCase::kFront, false, MarginSolve::kAlongAMotion);
BENCHMARK_CAPTURE(BM_ContactMargin, lateral_interior_point, ContactCase::kRight, false, MarginSolve::kInteriorPoint);
BENCHMARK_CAPTURE(BM_ContactMargin, lateral, ContactCase::kRight, false, MarginSolve::kPolish);
BENCHMARK_CAPTURE(BM_ContactMargin, lateral_along_a_motion, ContactCase::kRight, false, MarginSolve::kAlongAMotion);
BENCHMARK_CAPTURE(BM_ContactMargin, three_wheels_interior_point, ContactCase::kFront, true, MarginSolve::kInteriorPoint);
BENCHMARK_CAPTURE(BM_ContactMargin, three_wheels, ContactCase::kFront, true, MarginSolve::kPolish);
BENCHMARK_CAPTURE(BM_ContactMargin, three_wheels_along_a_motion, ContactCase::kFront, true, MarginSolve::kAlongAMotion);

}  // namespace

BENCHMARK_MAIN();
