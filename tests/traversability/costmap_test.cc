// Costmaps: the map_server files read back (YAML with yaml-cpp, the PGM parsed here) agree with
// direct slip evaluations at sampled cells, with map_server's own reading of the thresholds.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "slipnav/traversability/costmap_files.h"
#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/maps/sim/scenes.h"

namespace slipnav::traversability {
namespace {

struct Pgm {
  int w{0}, h{0};
  std::vector<unsigned char> px;
  int At(int row_from_top, int col) const { return px[static_cast<size_t>(row_from_top) * w + col]; }
};

Pgm ReadPgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  Pgm p;
  std::string magic;
  in >> magic;
  EXPECT_EQ(magic, "P5");
  in >> std::ws;
  while (in.peek() == '#') {
    std::string comment;
    std::getline(in, comment);
  }
  int maxval = 0;
  in >> p.w >> p.h >> maxval;
  EXPECT_EQ(maxval, 255);
  in.get();
  p.px.resize(static_cast<size_t>(p.w) * p.h);
  in.read(reinterpret_cast<char*>(p.px.data()), static_cast<std::streamsize>(p.px.size()));
  EXPECT_TRUE(in.good());
  return p;
}

TEST(Costmap, MapServerFilesMatchDirectEvaluations) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoRampScene());
  const traversability::PoseEvaluator ev(map, slip::LazaroRobot());
  traversability::CostmapOptions o;
  o.resolution_m = 0.25;
  o.headings = 8;
  const traversability::Costmap cm = traversability::ComputeCostmap(ev, o);
  const std::string dir = (std::filesystem::temp_directory_path() / "slipnav_costmap_test").string();
  std::filesystem::remove_all(dir);
  WriteCostmapFiles(cm, 0.2, dir);

  const YAML::Node y = YAML::LoadFile(dir + "/worst.yaml");
  EXPECT_EQ(y["image"].as<std::string>(), "worst.pgm");
  EXPECT_EQ(y["mode"].as<std::string>(), "scale");
  EXPECT_EQ(y["negate"].as<int>(), 0);
  const double res = y["resolution"].as<double>(), occ = y["occupied_thresh"].as<double>();
  const auto origin = y["origin"].as<std::vector<double>>();
  ASSERT_EQ(origin.size(), 3u);
  EXPECT_DOUBLE_EQ(res, 0.25);
  const Pgm worst = ReadPgm(dir + "/worst.pgm");
  const Pgm h0 = ReadPgm(dir + "/heading_00.pgm");
  ASSERT_EQ(worst.w, cm.width);
  ASSERT_EQ(worst.h, cm.height);
  // map_server (negate 0): occupancy p = (255 − v) / 255, lethal when p > occupied_thresh.
  auto lethal = [&](int v) { return (255.0 - v) / 255.0 > occ; };
  int checked = 0, lethal_cells = 0, unknown = 0;
  for (int r = 0; r < worst.h; r += 3)
    for (int c = 0; c < worst.w; c += 3) {
      // The cell's centre in the world, from the YAML's origin and resolution; image rows run down.
      const double x = origin[0] + (c + 0.5) * res, yw = origin[1] + (worst.h - 1 - r + 0.5) * res;
      if (map->SurfaceAt(x, yw) == maps::kNoSurface) {
        EXPECT_EQ(worst.At(r, c), 0);  // no ground: lethal
        ++unknown;
        continue;
      }
      double min_isg = 1.0;
      for (int k = 0; k < 8; ++k) {
        const traversability::PoseVerdict v = ev.Evaluate(x, yw, 2.0 * slip::kPi * k / 8);
        const double isg = v.valid() || v.rejection == traversability::Rejection::kBelowThreshold ? v.isg : 0.0;
        min_isg = std::min(min_isg, isg);
        if (k == 0) {
          EXPECT_NEAR(h0.At(r, c), 255.0 * isg, 0.5 + 1e-3) << x << " " << yw;
        }
      }
      EXPECT_NEAR(worst.At(r, c), 255.0 * min_isg, 0.5 + 1e-3) << x << " " << yw;
      // Lethal exactly where some heading has Isg below the threshold (away from the rounding).
      if (std::abs(min_isg - 0.2) > 0.01) {
        EXPECT_EQ(lethal(worst.At(r, c)), min_isg < 0.2) << x << " " << yw;
      }
      lethal_cells += lethal(worst.At(r, c));
      ++checked;
    }
  EXPECT_GT(checked, 50);
  EXPECT_GT(lethal_cells, 0);
  EXPECT_LT(lethal_cells, checked);
  // On the steep ramp heading up it (x ≈ 3, y ≈ −1.5) lethal; on level ground free.
  auto pixel_of = [&](const Pgm& p, double x, double yw) {
    const int c = static_cast<int>((x - origin[0]) / res), rb = static_cast<int>((yw - origin[1]) / res);
    return p.At(p.h - 1 - rb, c);
  };
  EXPECT_TRUE(lethal(pixel_of(h0, 3.0, -1.5)));
  EXPECT_FALSE(lethal(pixel_of(h0, -2.0, -1.5)));
  EXPECT_EQ(pixel_of(h0, -2.0, -1.5), 255);  // level: Isg 1
  // The three-valued map: as map_server reads it in mode trinary (negate 0, p = (255 − v) / 255:
  // occupied above occupied_thresh, free below free_thresh, unknown between), unknown exactly where
  // there is no ground, lethal exactly where the worst heading is below the threshold.
  const YAML::Node yt = YAML::LoadFile(dir + "/worst_trinary.yaml");
  EXPECT_EQ(yt["mode"].as<std::string>(), "trinary");
  const double t_occ = yt["occupied_thresh"].as<double>(), t_free = yt["free_thresh"].as<double>();
  const Pgm tri = ReadPgm(dir + "/worst_trinary.pgm");
  int tri_unknown = 0;
  for (int r = 0; r < tri.h; ++r)
    for (int c = 0; c < tri.w; ++c) {
      const double p = (255.0 - tri.At(r, c)) / 255.0;
      const int occupancy = p > t_occ ? 100 : (p < t_free ? 0 : -1);
      const float w = cm.WorstAt(tri.h - 1 - r, c);
      const int expected = !std::isfinite(w) ? -1 : (w < 0.2f ? 100 : 0);
      EXPECT_EQ(occupancy, expected) << r << " " << c;
      tri_unknown += occupancy == -1;
    }
  EXPECT_GT(tri_unknown, 0);
  // The raw layers: (1 + headings) float layers, row 0 at the lowest y, NaN unknown.
  EXPECT_EQ(std::filesystem::file_size(dir + "/layers.f32"),
            static_cast<std::uintmax_t>((1 + cm.headings) * cm.width * cm.height) * sizeof(float));
  std::ifstream raw(dir + "/layers.f32", std::ios::binary);
  std::vector<float> layers(static_cast<size_t>((1 + cm.headings) * cm.width * cm.height));
  raw.read(reinterpret_cast<char*>(layers.data()), static_cast<std::streamsize>(layers.size() * sizeof(float)));
  const int c = static_cast<int>((3.0 - origin[0]) / res), rb = static_cast<int>((-1.5 - origin[1]) / res);
  EXPECT_FLOAT_EQ(layers[static_cast<size_t>(cm.width * cm.height) + static_cast<size_t>(rb) * cm.width + c],
                  cm.At(0, rb, c));
  std::filesystem::remove_all(dir);
}

// The verdict counts cover every state with ground; on Tab. 4 obstacle A (a 0.2-friction ramp
// behind 1.0-friction ground) the paper's model has no index for some states, which the mechanics
// model evaluates (docs/mechanics-model.md, M7).
TEST(Costmap, VerdictCountsAndTheMechanicsModelEvaluatesWhatThePapersCannot) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeGeneratedScene("tab4-a").truth);
  traversability::CostmapOptions co;
  co.resolution_m = 0.05;
  co.headings = 16;
  std::array<traversability::Costmap, 2> cm;
  for (int m = 0; m < 2; ++m) {
    traversability::PoseEvaluatorOptions eo;
    eo.model = m ? traversability::Model::kMechanics : traversability::Model::kPaper;
    cm[m] = traversability::ComputeCostmap(traversability::PoseEvaluator(map, slip::LazaroRobot(), eo), co);
    long ground = 0, total = 0;
    for (float v : cm[m].worst) ground += std::isfinite(v);
    for (long n : cm[m].verdicts) total += n;
    EXPECT_EQ(total, ground * co.headings);
  }
  const auto failures = [](const traversability::Costmap& c) {
    return c.verdicts[static_cast<size_t>(traversability::Rejection::kModelFailure)];
  };
  EXPECT_GT(failures(cm[0]), 0);
  EXPECT_LT(failures(cm[1]), failures(cm[0]));
  std::printf("tab4-a truth, 0.05 m x 16 headings: model_failure %ld (rules) vs %ld (mechanics)\n", failures(cm[0]),
              failures(cm[1]));
  // The geometric rejections do not depend on the slip model.
  for (auto r : {traversability::Rejection::kOffMap, traversability::Rejection::kWheelOverGap, traversability::Rejection::kUnsupportedSplit,
                 traversability::Rejection::kLiftedWheel})
    EXPECT_EQ(cm[0].verdicts[static_cast<size_t>(r)], cm[1].verdicts[static_cast<size_t>(r)]) << ToString(r);
}

}  // namespace
}  // namespace slipnav::traversability

namespace slipnav::traversability {
namespace {

// The same costmap, bit for bit, for any thread count: each cell is computed whole by one thread
// and the verdict counts are integer sums. Compared against one thread, on the two-ramp scene
// (lethal, valid, unknown and off-map cells) and on a window of it.
TEST(Costmap, AnyThreadCountGivesTheSameCostmapBitForBit) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoRampScene());
  const PoseEvaluator ev(map, slip::LazaroRobot());
  CostmapOptions o;
  o.resolution_m = 0.2;
  o.headings = 6;
  o.threads = 1;
  const Costmap one = ComputeCostmap(ev, o);
  std::int64_t states = 0;
  for (std::int64_t v : one.verdicts) states += v;
  ASSERT_GT(states, 1000);
  ASSERT_GT(one.verdicts[static_cast<size_t>(Rejection::kNone)], 0);
  ASSERT_GT(one.verdicts[static_cast<size_t>(Rejection::kBelowThreshold)], 0);
  for (int threads : {2, 3, 8, 0}) {
    o.threads = threads;
    const Costmap many = ComputeCostmap(ev, o);
    ASSERT_EQ(many.isg.size(), one.isg.size());
    EXPECT_EQ(std::memcmp(many.isg.data(), one.isg.data(), one.isg.size() * sizeof(float)), 0) << threads;
    EXPECT_EQ(std::memcmp(many.worst.data(), one.worst.data(), one.worst.size() * sizeof(float)), 0) << threads;
    EXPECT_EQ(many.verdicts, one.verdicts) << threads;
  }
  const CostmapGrid g = CostmapGridFor(*map, o.resolution_m);
  const CellWindow win{3, 5, g.height - 6, g.width - 9};
  const Costmap w1 = ComputeCostmapWindow(ev, o.headings, g, win, 1);
  const Costmap w4 = ComputeCostmapWindow(ev, o.headings, g, win, 4);
  EXPECT_EQ(std::memcmp(w1.isg.data(), w4.isg.data(), w1.isg.size() * sizeof(float)), 0);
  EXPECT_EQ(w1.verdicts, w4.verdicts);
}

// With the contact-set margin each state starts from its neighbour's optimum (the cell to the left,
// in chains aligned on the grid's columns, the chain's cells left of a window evaluated first and
// not reported): windows that start and end inside chains, on one thread and two, give the whole
// costmap's values bit for bit, and each value is the state's own cold evaluation to 1e-6.
TEST(Costmap, ContactSetChainsGiveTheSameCostmapInAnyWindowAndTheColdValues) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoRampScene());
  PoseEvaluatorOptions eo;
  eo.model = Model::kContactSet;
  const PoseEvaluator ev(map, slip::LazaroRobot(), eo);
  const CostmapGrid g = CostmapGridFor(*map, 0.1);
  const int headings = 4;
  const CellWindow whole_rows{20, 0, 8, g.width};
  const Costmap whole = ComputeCostmapWindow(ev, headings, g, whole_rows, 1);
  ASSERT_GT(whole.verdicts[static_cast<size_t>(Rejection::kNone)], 100);
  for (const CellWindow& win : {CellWindow{22, 7, 5, 37}, CellWindow{20, 33, 8, g.width - 40}}) {
    for (int threads : {1, 2}) {
      const Costmap part = ComputeCostmapWindow(ev, headings, g, win, threads);
      for (int k = 0; k < headings; ++k)
        for (int r = 0; r < win.rows; ++r)
          for (int c = 0; c < win.cols; ++c) {
            const float a = part.isg[(static_cast<size_t>(k) * win.rows + r) * win.cols + c];
            const float b = whole.isg[(static_cast<size_t>(k) * whole.height + r + win.row0 - whole_rows.row0) * whole.width +
                                      c + win.col0];
            ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "window at column " << win.col0 << ", cell " << r << ", " << c;
          }
    }
  }
  int compared = 0;
  for (int r = 0; r < whole.height; ++r)
    for (int c = 0; c < whole.width; c += 3)
      for (int k = 0; k < headings; ++k) {
        const float got = whole.isg[(static_cast<size_t>(k) * whole.height + r) * whole.width + c];
        if (std::isnan(got)) continue;
        const PoseVerdict cold = ev.Evaluate(g.origin_xy.x() + (c + 0.5) * g.resolution_m,
                                             g.origin_xy.y() + (whole_rows.row0 + r + 0.5) * g.resolution_m, whole.YawRad(k));
        const bool isg_verdict = cold.valid() || cold.rejection == Rejection::kBelowThreshold;
        EXPECT_NEAR(got, isg_verdict ? cold.isg : 0.0, 1e-6) << r << ", " << c << ", " << k;
        ++compared;
      }
  EXPECT_GT(compared, 500);
}

}  // namespace
}  // namespace slipnav::traversability

namespace slipnav::traversability {
namespace {

// An incremental update: the two-ramp scene's costmap, then the gentle ramp's friction lowered to
// 0.25 (a wet patch: its states change verdicts). Recomputing only the cells within the evaluator's
// reach of the ramp gives the full recomputation on the new map, bit for bit: values, worst case,
// rejections and verdict counts.
TEST(Costmap, AnUpdatedWindowIsTheFullRecomputation) {
  const maps::TerrainMap before = maps::MakeTwoRampScene();
  std::vector<maps::PlanarSurface> surfaces = before.surfaces();
  // The surface with the smallest footprint among the inclined ones.
  int changed = -1;
  double smallest = 1e9;
  Eigen::AlignedBox2d box;
  for (int i = 0; i < static_cast<int>(surfaces.size()); ++i) {
    if (surfaces[i].InclinationRad() < 0.05 || !surfaces[i].traversable) continue;
    Eigen::AlignedBox2d b;
    for (const auto& p : surfaces[i].boundary_W) b.extend(p.head<2>());
    if (b.volume() < smallest) smallest = b.volume(), changed = i, box = b;
  }
  ASSERT_GE(changed, 0);
  surfaces[changed].mu_s = 0.25;
  auto map_before = std::make_shared<const maps::TerrainMap>(before);
  auto map_after = std::make_shared<const maps::TerrainMap>(surfaces, before.edges(), before.pairs(),
                                                             before.index_options(), before.frame_origin_m());
  const PoseEvaluator ev_before(map_before, slip::LazaroRobot()), ev_after(map_after, slip::LazaroRobot());
  CostmapOptions o;
  o.resolution_m = 0.1;
  o.headings = 8;
  o.threads = 2;
  Costmap updated = ComputeCostmap(ev_before, o);
  const Costmap full = ComputeCostmap(ev_after, o);
  const CostmapGrid grid = CostmapGridFor(*map_after, o.resolution_m);
  const CellWindow win = WindowAround(grid, box, ev_after.reach_xy_m());
  ASSERT_GT(win.rows * win.cols, 0);
  ASSERT_LT(win.rows * win.cols, grid.width * grid.height);  // a part of the map, not all of it
  ASSERT_NE(updated.verdicts, full.verdicts);                // the friction changed verdicts
  UpdateCostmapWindow(ev_after, grid, win, 2, &updated);
  EXPECT_EQ(std::memcmp(updated.isg.data(), full.isg.data(), full.isg.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(updated.worst.data(), full.worst.data(), full.worst.size() * sizeof(float)), 0);
  EXPECT_EQ(updated.rejection, full.rejection);
  EXPECT_EQ(updated.verdicts, full.verdicts);
  // Every cell outside the window kept its value: none of them can reach the ramp.
  const Costmap again = ComputeCostmap(ev_before, o);
  int differing_outside = 0;
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c) {
      const bool inside = r >= win.row0 && r < win.row0 + win.rows && c >= win.col0 && c < win.col0 + win.cols;
      const float a = again.WorstAt(r, c), b = full.WorstAt(r, c);
      if (!inside && !(a == b || (std::isnan(a) && std::isnan(b)))) ++differing_outside;
    }
  EXPECT_EQ(differing_outside, 0);
  // A costmap of another grid, or one without rejections, is refused.
  Costmap other = full;
  other.rejection.clear();
  EXPECT_THROW(UpdateCostmapWindow(ev_after, grid, win, 1, &other), std::invalid_argument);
  CostmapGrid coarse = grid;
  coarse.resolution_m = 0.2;
  Costmap copy = full;
  EXPECT_THROW(UpdateCostmapWindow(ev_after, coarse, win, 1, &copy), std::invalid_argument);
}

TEST(Costmap, TheWindowAroundAChangeHoldsTheCellsWithinReach) {
  CostmapGrid g;
  g.origin_xy = {-1.0, 2.0};
  g.resolution_m = 0.1;
  g.width = 100;
  g.height = 50;
  // A change in [1, 1.2] × [3, 3.1] seen from 0.26 m: centres from x = 0.74 to 1.46 (cells 17..24:
  // centre of cell c at −1 + (c + ½)·0.1), y from 2.74 to 3.36 (rows 7..13).
  const CellWindow w = WindowAround(g, Eigen::AlignedBox2d(Eigen::Vector2d(1.0, 3.0), Eigen::Vector2d(1.2, 3.1)), 0.26);
  EXPECT_EQ(w.col0, 17);
  EXPECT_EQ(w.col0 + w.cols - 1, 24);
  EXPECT_EQ(w.row0, 7);
  EXPECT_EQ(w.row0 + w.rows - 1, 13);
  // Clipped at the grid, and empty far outside it.
  const CellWindow edge = WindowAround(g, Eigen::AlignedBox2d(Eigen::Vector2d(-5, -5), Eigen::Vector2d(-0.95, 2.05)), 0.0);
  EXPECT_EQ(edge.col0, 0);
  EXPECT_EQ(edge.row0, 0);
  const CellWindow none = WindowAround(g, Eigen::AlignedBox2d(Eigen::Vector2d(50, 50), Eigen::Vector2d(51, 51)), 1.0);
  EXPECT_EQ(none.rows * none.cols, 0);
}

}  // namespace
}  // namespace slipnav::traversability
