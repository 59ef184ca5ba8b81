// Validity checks per second (Google Benchmark) on the two-ramp scene: the slip-aware check, the
// same with FCL body collision, and a slope-only baseline (the same terrain lookups and settled
// pose, only the inclination tested), each as the validity checker asks it (PoseModel::Check);
// the slip-aware verdict with its margins (Evaluate); the costmap of the scene on 1 and 2 threads (states per
// second of wall time); and an incremental update of a 10 m × 10 m window of a terrain field.
// Run: cmake --workflow --preset bench && build/bench/bench/planner_bench

#include <benchmark/benchmark.h>

#include <random>

#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/maps/sim/scenes.h"
#include "slipnav/traversability/costmap.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace {

using namespace slipnav;

std::vector<std::array<double, 3>> Poses() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-2.5, 7.0), uy(-2.8, 2.8), ut(-slip::kPi, slip::kPi);
  std::vector<std::array<double, 3>> p(4096);
  for (auto& q : p) q = {ux(rng), uy(rng), ut(rng)};
  return p;
}

// Occupied space for the collision variant: 60 boulders (0.3 m cubes) on the ground and a 1 m wall
// round the scene, in 5 cm cells.
std::shared_ptr<const traversability::BodyCollision> Obstacles(const maps::TerrainMap& map, std::size_t* cells) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ux(map.min_xy().x(), map.max_xy().x()), uy(map.min_xy().y(), map.max_xy().y());
  std::vector<Eigen::Vector3d> pts;
  for (int b = 0; b < 60; ++b) {
    const double cx = ux(rng), cy = uy(rng);
    const double z0 = map.HeightAt(cx, cy).value_or(0.0);
    for (double x = -0.15; x < 0.15; x += 0.05)
      for (double y = -0.15; y < 0.15; y += 0.05)
        for (double z = 0.0; z < 0.3; z += 0.05) pts.emplace_back(cx + x, cy + y, z0 + z + 0.025);
  }
  const Eigen::Vector2d lo = map.min_xy(), hi = map.max_xy();
  for (double z = 0.0; z < 1.0; z += 0.05) {
    for (double x = lo.x(); x <= hi.x(); x += 0.05) {
      pts.emplace_back(x, lo.y() - 0.05, z);
      pts.emplace_back(x, hi.y() + 0.05, z);
    }
    for (double y = lo.y(); y <= hi.y(); y += 0.05) {
      pts.emplace_back(lo.x() - 0.05, y, z);
      pts.emplace_back(hi.x() + 0.05, y, z);
    }
  }
  maps::OccupancyMap occupancy;
  occupancy.resolution_m = 0.05;
  occupancy.occupied_W = std::move(pts);
  auto c = std::make_shared<const traversability::BodyCollision>(occupancy, traversability::BodyBoxFor(slip::LazaroRobot()));
  *cells = c->occupied_cells();
  return c;
}

// Each pose's verdict: the validity checker's question (PoseModel::Check) or, with `full`, the
// whole verdict with its margins (Evaluate, what a costmap keeps).
void Check(benchmark::State& st, bool slope_only, bool collision = false, bool full = false) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoRampScene());
  traversability::PoseEvaluatorOptions opt;
  opt.slope_only = slope_only;
  std::size_t cells = 0;
  if (collision) opt.collision = Obstacles(*map, &cells);
  const traversability::PoseEvaluator ev(map, slip::LazaroRobot(), opt);
  const auto poses = Poses();
  size_t i = 0, valid = 0;
  for (auto _ : st) {
    const auto& p = poses[i++ & 4095];
    if (full) {
      const traversability::PoseVerdict v = ev.Evaluate(p[0], p[1], p[2]);
      benchmark::DoNotOptimize(v.isg);
      valid += v.valid();
    } else {
      const traversability::Rejection r = ev.Check(p[0], p[1], p[2]);
      benchmark::DoNotOptimize(r);
      valid += r == traversability::Rejection::kNone;
    }
  }
  st.SetItemsProcessed(st.iterations());
  st.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(st.iterations());
  if (collision) st.counters["occupied_cells"] = static_cast<double>(cells);
}

// The whole scene's costmap at 0.05 m x 16 headings, on st.range(0) threads.
void BM_Costmap(benchmark::State& st) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoRampScene());
  const traversability::PoseEvaluator ev(map, slip::LazaroRobot());
  traversability::CostmapOptions o;
  o.resolution_m = 0.05;
  o.headings = 16;
  o.threads = static_cast<int>(st.range(0));
  std::int64_t states = 0;
  for (auto _ : st) {
    const traversability::Costmap cm = traversability::ComputeCostmap(ev, o);
    states = static_cast<std::int64_t>(cm.width) * cm.height * cm.headings;
    benchmark::DoNotOptimize(cm.isg.data());
  }
  st.SetItemsProcessed(st.iterations() * states);
  st.counters["states"] = static_cast<double>(states);
}

// An incremental update: the cells of a 10 m × 10 m window (5 cm, 16 headings: 640 k states) in the
// middle of a 30 m terrain field of ramps, ridges, valleys and steps recomputed into the field's
// costmap, on st.range(0) threads.
void BM_CostmapUpdate(benchmark::State& st) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTerrainField(30.0).truth);
  const traversability::PoseEvaluator ev(map, slip::LazaroRobot());
  const traversability::CostmapGrid grid = traversability::CostmapGridFor(*map, 0.05);
  traversability::CostmapOptions o;
  o.resolution_m = 0.05;
  o.headings = 16;
  traversability::Costmap cm = traversability::ComputeCostmap(ev, o);
  const traversability::CellWindow win{(grid.height - 200) / 2, (grid.width - 200) / 2, 200, 200};
  for (auto _ : st) {
    traversability::UpdateCostmapWindow(ev, grid, win, static_cast<int>(st.range(0)), &cm);
    benchmark::DoNotOptimize(cm.isg.data());
  }
  const std::int64_t states = static_cast<std::int64_t>(win.rows) * win.cols * o.headings;
  st.SetItemsProcessed(st.iterations() * states);
  st.counters["states"] = static_cast<double>(states);
  st.counters["window_m"] = win.cols * 0.05;
}

void BM_SlipCheck(benchmark::State& st) { Check(st, false); }
void BM_SlopeOnlyCheck(benchmark::State& st) { Check(st, true); }
void BM_SlipCheckWithCollision(benchmark::State& st) { Check(st, false, true); }
void BM_SlipEvaluate(benchmark::State& st) { Check(st, false, false, true); }
BENCHMARK(BM_SlipCheck);
BENCHMARK(BM_SlipCheckWithCollision);
BENCHMARK(BM_SlipEvaluate);
BENCHMARK(BM_SlopeOnlyCheck);
BENCHMARK(BM_Costmap)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CostmapUpdate)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
