// Validity checks per second (Google Benchmark) on the two-ramp scene: the slip-aware check and a
// slope-only baseline (the same terrain lookups and settled pose, only the inclination tested).
// Run: cmake --workflow --preset bench && build/bench/bench/planner_bench

#include <benchmark/benchmark.h>

#include <random>

#include "slipnav/maps/scenes.h"
#include "slipnav/planner/pose_evaluator.h"

namespace {

using namespace slipnav;

std::vector<std::array<double, 3>> Poses() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-2.5, 7.0), uy(-2.8, 2.8), ut(-slip::kPi, slip::kPi);
  std::vector<std::array<double, 3>> p(4096);
  for (auto& q : p) q = {ux(rng), uy(rng), ut(rng)};
  return p;
}

void Check(benchmark::State& st, bool slope_only) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoRampScene());
  planner::PoseEvaluatorOptions opt;
  opt.slope_only = slope_only;
  const planner::PoseEvaluator ev(map, slip::LazaroRobot(), opt);
  const auto poses = Poses();
  size_t i = 0, valid = 0;
  for (auto _ : st) {
    const auto& p = poses[i++ & 4095];
    const planner::PoseVerdict v = ev.Evaluate(p[0], p[1], p[2]);
    benchmark::DoNotOptimize(v.isg);
    valid += v.valid();
  }
  st.SetItemsProcessed(st.iterations());
  st.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(st.iterations());
}

void BM_SlipCheck(benchmark::State& st) { Check(st, false); }
void BM_SlopeOnlyCheck(benchmark::State& st) { Check(st, true); }
BENCHMARK(BM_SlipCheck);
BENCHMARK(BM_SlopeOnlyCheck);

}  // namespace

BENCHMARK_MAIN();
