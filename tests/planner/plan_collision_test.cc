// Plans with body collision and across an oblique edge: a plan goes round a wall (no path when the
// gap is closed); a lateral descent whose only safe heading across the edge is the one the path uses.

#include <gtest/gtest.h>

#include <cmath>

#include "slipnav/maps/sim/scenes.h"
#include "../traversability/wall_scene.h"
#include "slipnav/planner/planning.h"
#include "slipnav/traversability/body_collision.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::planner {
namespace {

using traversability::BodyBoxFor;
using traversability::BodyCollision;
using traversability::PoseEvaluator;
using traversability::PoseEvaluatorOptions;
using traversability::PoseVerdict;
using traversability::Rejection;

constexpr double kDeg = slip::kPi / 180.0;

using testing::LevelGround;
using testing::Wall;

TEST(BodyCollision, PlanGoesRoundTheWall) {
  PoseEvaluatorOptions opt;
  opt.collision = std::make_shared<const BodyCollision>(maps::OccupancyMap{0.05, Wall()}, BodyBoxFor(slip::LazaroRobot()));
  auto ev = std::make_shared<const PoseEvaluator>(LevelGround(), slip::LazaroRobot(), opt);
  PlanRequest req;
  req.start = {-1.5, -1.5, 0.0};
  req.goal = {2.5, -1.5, 0.0};
  req.time_s = 5.0;
  req.seed = 4;
  const PlanReport rep = Plan(ev, req);
  ASSERT_EQ(rep.status, PlanStatus::kFound) << rep.message;
  bool through_gap = false;
  for (const PathState& s : rep.path) {
    EXPECT_TRUE(s.verdict.valid());
    // Re-evaluated independently: no state of the path has its box in the wall.
    const PoseVerdict v = ev->Evaluate(s.pose.x, s.pose.y, s.pose.yaw_rad);
    EXPECT_NE(v.rejection, Rejection::kCollision);
    if (s.pose.x > 0.7 && s.pose.x < 1.3) through_gap = through_gap || s.pose.y > 0.5;
  }
  EXPECT_TRUE(through_gap);
  ASSERT_TRUE(rep.rejected.count("collision"));
  EXPECT_GT(rep.rejected.at("collision"), 0);
  // Without the gap there is no path.
  PoseEvaluatorOptions closed;
  closed.collision = std::make_shared<const BodyCollision>(maps::OccupancyMap{0.05, Wall(3.0)}, BodyBoxFor(slip::LazaroRobot()));
  req.time_s = 1.0;
  EXPECT_EQ(Plan(std::make_shared<const PoseEvaluator>(LevelGround(), slip::LazaroRobot(), closed), req).status,
            PlanStatus::kNoPath);
}

// A lateral descent like Tab. 4 B — S1 pitched −5°, S2 rolled 6° and pitched 12°,
// μs 0.35, meeting along an oblique edge — where the robot can straddle the edge in four windows of
// headings (the four pairs on S2) and elsewhere lifts a wheel; in three of them Isg < 0.2, so only
// one heading across is safe (swept at 1°: [144°, 177°]). Both surfaces alone are safe. The planner has to find that window, and every straddling state of its path lies in it.
TEST(LateralDescent, TheOnlySafeHeadingAcrossTheEdgeIsTheOneThePathUses) {
  maps::TwoPlaneScene sc;
  sc.lateral = true;
  sc.s1 = {0.0, -5.0 * kDeg};
  sc.s2 = {6.0 * kDeg, 12.0 * kDeg};
  sc.mu_s1 = sc.mu_s2 = 0.35;
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoPlaneScene(sc));
  auto ev = std::make_shared<const PoseEvaluator>(map, slip::LazaroRobot());
  const maps::Edge& edge = map->edges()[0];
  const Eigen::Vector3d mid = 0.5 * (edge.a_W + edge.b_W);
  // The window, swept at 1° on the edge: one interval of headings, narrow.
  std::vector<int> safe;
  int straddle_unsafe = 0;
  for (int deg = 0; deg < 360; ++deg) {  // [0°, 360°): the window lies about 160°
    const PoseVerdict v = ev->Evaluate(mid.x(), mid.y(), deg * kDeg);
    if (v.valid()) safe.push_back(deg);
    straddle_unsafe += v.rejection == Rejection::kBelowThreshold;
  }
  EXPECT_GT(straddle_unsafe, 90) << "the other crossing directions exist and are unsafe";
  ASSERT_FALSE(safe.empty());
  // The longest run of consecutive safe degrees is the window; at its borders Isg crosses 0.2, and a
  // lone degree elsewhere may pass too (one was seen at 52°, where a pair's Isg touches 0.2).
  int lo = safe.front(), hi = safe.front(), run_lo = safe.front();
  for (size_t i = 1; i <= safe.size(); ++i) {
    if (i < safe.size() && safe[i] == safe[i - 1] + 1) continue;
    if (safe[i - 1] - run_lo > hi - lo) {
      lo = run_lo;
      hi = safe[i - 1];
    }
    if (i < safe.size()) run_lo = safe[i];
  }
  EXPECT_LE(hi - lo, 45) << "one narrow window: " << ::testing::PrintToString(safe);
  EXPECT_GE(hi - lo + 1, static_cast<int>(0.9 * static_cast<double>(safe.size()))) << ::testing::PrintToString(safe);
  for (int deg : {0, 90, -90}) EXPECT_FALSE(ev->Evaluate(mid.x(), mid.y(), deg * kDeg).valid()) << deg;
  EXPECT_GE(ev->Evaluate(-1.0, 1.2, 0.0).isg, 0.5);
  EXPECT_GE(ev->Evaluate(1.0, -1.2, 0.0).isg, 0.3);

  PlanRequest req;
  req.start = {-1.8, 1.3, 0.0};
  req.goal = {1.8, -1.3, 0.0};
  req.time_s = 10.0;
  req.seed = 7;
  const PlanReport rep = Plan(ev, req);
  ASSERT_EQ(rep.status, PlanStatus::kFound) << rep.message;
  int straddling = 0;
  for (const PathState& s : rep.path) {
    const PoseVerdict v = ev->Evaluate(s.pose.x, s.pose.y, s.pose.yaw_rad);
    ASSERT_TRUE(v.valid());
    if (v.single_surface) continue;
    ++straddling;
    // On the edge the heading is inside the window (±5° for the window's drift along the crossing).
    double deg = std::fmod(s.pose.yaw_rad / kDeg, 360.0);
    if (deg < 0.0) deg += 360.0;
    EXPECT_TRUE(deg >= lo - 5 && deg <= hi + 5) << "heading " << deg << " outside [" << lo << ", " << hi << "]";
  }
  EXPECT_GT(straddling, 0) << "the path crosses the edge";
}

}  // namespace
}  // namespace slipnav::planner
