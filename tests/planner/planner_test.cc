// Slip-aware planning: the motion validator's separate steps, the two-ramp scene (a steep ramp
// straight ahead that the slip index forbids, a gentle one aside) and Tab. 4 obstacle A.

#include <gtest/gtest.h>

#include <cmath>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "slipnav/maps/sim/scenes.h"
#include "slipnav/perception/cloud.h"
#include "slipnav/perception/pipeline.h"
#include "slipnav/traversability/body_collision.h"
#include "slipnav/planner/ompl_adapters.h"
#include "slipnav/planner/planning.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::planner {
namespace {

using traversability::PoseEvaluator;
using traversability::PoseEvaluatorOptions;
using traversability::Rejection;

constexpr double kDeg = slip::kPi / 180.0;

TEST(MotionValidator, HeadingAndPositionStepsAreSeparate) {
  auto space = std::make_shared<ompl::base::SE2StateSpace>();
  ompl::base::RealVectorBounds b(2);
  b.setLow(-5);
  b.setHigh(5);
  space->setBounds(b);
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  SlipMotionValidator mv(si, 0.02, 0.05);
  ompl::base::ScopedState<ompl::base::SE2StateSpace> a(space), c(space), d(space);
  a->setXY(0, 0);
  a->setYaw(0);
  c->setXY(0, 0);
  c->setYaw(slip::kPi / 2);
  d->setXY(1, 0);
  d->setYaw(0);
  EXPECT_EQ(mv.Steps(a.get(), c.get()), 32u);  // ceil((π/2)/0.05)
  EXPECT_EQ(mv.Steps(a.get(), d.get()), 50u);  // 1 m / 0.02 m
}

class TwoRampPlanning : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = std::make_shared<const maps::TerrainMap>(maps::MakeTwoRampScene());
    ev_ = std::make_shared<const PoseEvaluator>(map_, slip::LazaroRobot());
    Lg_ = 0.5 / std::tan(8 * kDeg);
  }
  std::shared_ptr<const maps::TerrainMap> map_;
  std::shared_ptr<const PoseEvaluator> ev_;
  double Lg_{0};
};

TEST_F(TwoRampPlanning, DetoursAroundTheSteepRamp) {
  PlanRequest req;
  req.start = {-2.0, -1.5, 0.0};
  req.goal = {Lg_ + 1.5, -1.5, 0.0};
  req.seed = 7;
  req.time_s = 10.0;
  // The straight line crosses the steep ramp, which the slip index forbids.
  bool straight_ok = true;
  for (double t = 0; t <= 1.0; t += 0.01)
    straight_ok = straight_ok && ev_->Evaluate(req.start.x + t * (req.goal.x - req.start.x), -1.5, 0.0).valid();
  EXPECT_FALSE(straight_ok);
  const PlanReport rep = Plan(ev_, req);
  ASSERT_EQ(rep.status, PlanStatus::kFound) << rep.message;
  ASSERT_FALSE(rep.path.empty());
  EXPECT_GE(*rep.min_isg, 0.2);
  const double steep_isg = 1.0 - std::tan(26 * kDeg) / 0.6;
  for (const PathState& s : rep.path) {
    EXPECT_TRUE(s.verdict.valid());
    for (maps::SurfaceId id : s.verdict.wheel_surface) EXPECT_NE(id, 2) << "a wheel on the steep ramp";
    if (s.verdict.single_surface && s.verdict.wheel_surface[0] == 1) {
      EXPECT_NEAR(s.verdict.isg, 1.0 - std::tan(8 * kDeg) / 0.6, 1e-9);  // on the gentle ramp (I4)
    }
    EXPECT_GT(s.verdict.isg, steep_isg);
  }
  // Dense: consecutive states at most 1 cm and 1° apart.
  for (size_t i = 1; i < rep.path.size(); ++i) {
    const Pose2& a = rep.path[i - 1].pose;
    const Pose2& b = rep.path[i].pose;
    EXPECT_LE(std::hypot(b.x - a.x, b.y - a.y), 0.01 + 1e-9);
    EXPECT_LE(std::abs(std::remainder(b.yaw_rad - a.yaw_rad, 2 * slip::kPi)), 1 * kDeg + 1e-9);
  }
  EXPECT_GT(rep.rejected.count("isg_below_threshold"), 0u);
  EXPECT_NEAR(rep.path.back().pose.x, req.goal.x, 0.1);
}

TEST_F(TwoRampPlanning, InvalidStartGoalAndPlanner) {
  PlanRequest req;
  req.start = {Lg_ - 0.3, -1.5, 0.0};  // on the steep ramp
  req.goal = {Lg_ + 1.5, -1.5, 0.0};
  PlanReport rep = Plan(ev_, req);
  EXPECT_EQ(rep.status, PlanStatus::kStartInvalid);
  EXPECT_EQ(rep.start_verdict.rejection, Rejection::kBelowThreshold);
  req.start = {-2.0, -1.5, 0.0};
  req.goal = {50.0, 0.0, 0.0};
  EXPECT_EQ(Plan(ev_, req).status, PlanStatus::kGoalInvalid);
  req.goal = {Lg_ + 1.5, -1.5, 0.0};
  req.planner = "Dijkstra";
  EXPECT_EQ(Plan(ev_, req).status, PlanStatus::kBadRequest);
}

}  // namespace
}  // namespace slipnav::planner

namespace slipnav::planner {
namespace {

// Tab. 4 obstacle A (slip-model.md §12.3) across the whole map: with μs2 = 0.2 the surface beyond the edge is
// below the threshold on its own (1 − tan θ2 / 0.2 = 0.12), so there is no safe path; with μs2 = 1.0
// the direct crossing is taken.
TEST(Tab4Planning, FrontalAscentDependsOnTheFrictionOfS2) {
  for (double mu2 : {0.2, 1.0}) {
    maps::TwoPlaneScene sc = maps::Tab4Scene('A');
    sc.mu_s2 = mu2;
    auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoPlaneScene(sc));
    auto ev = std::make_shared<const PoseEvaluator>(map, slip::LazaroRobot());
    const double theta2 = map->surfaces()[1].InclinationRad();
    PlanRequest req;
    req.start = {-1.5, 0.0, 0.0};
    req.goal = {1.5, 0.0, 0.0};
    req.seed = 11;
    req.time_s = 1.0;
    const PlanReport rep = Plan(ev, req);
    if (mu2 == 0.2) {
      EXPECT_LT(1.0 - std::tan(theta2) / 0.2, 0.2);
      EXPECT_EQ(rep.status, PlanStatus::kGoalInvalid);  // the goal lies on S2
      req.goal = {-0.5, 1.0, 0.0};                       // both ends on S1: found, never on S2
      const PlanReport on_s1 = Plan(ev, req);
      ASSERT_EQ(on_s1.status, PlanStatus::kFound);
      for (const auto& s : on_s1.path)
        for (maps::SurfaceId id : s.verdict.wheel_surface) EXPECT_EQ(id, 0);
    } else {
      ASSERT_EQ(rep.status, PlanStatus::kFound) << rep.message;
      EXPECT_GE(*rep.min_isg, 0.2);
      EXPECT_LT(rep.length_m, 3.5);  // essentially the direct crossing (3 m)
      bool crossed = false;
      for (const auto& s : rep.path) crossed |= !s.verdict.single_surface;
      EXPECT_TRUE(crossed);
    }
  }
}

}  // namespace
}  // namespace slipnav::planner

namespace slipnav::planner {
namespace {

// Shortcutting puts states between the motion validator's check points; where a path grazes an
// edge or a lifting wheel of a segmented map, the simplified path's new check points can fall in a
// window narrower than a step. Whatever the seed, Plan returns a path that passes the re-check:
// every state of it is re-evaluated here. The map is the shipped two-ramp cloud, segmented, with
// its occupancy: what `slipnav plan` and the node plan over by default.
TEST(SegmentedTwoRamps, EverySeedGivesAPathThatPassesTheRecheck) {
  const perception::SegmentResult seg =
      perception::SegmentCloud(perception::ReadCloud(SLIPNAV_SCENE_DIR "/two-ramp.pcd"), {});
  PoseEvaluatorOptions eo;
  eo.collision = std::make_shared<const traversability::BodyCollision>(
      seg.occupancy, traversability::BodyBoxFor(slip::LazaroRobot()));
  const auto ev = std::make_shared<const PoseEvaluator>(std::make_shared<const maps::TerrainMap>(seg.map),
                                                        slip::LazaroRobot(), eo);
  int planners_own = 0;
  for (unsigned seed = 20; seed <= 27; ++seed) {
    PlanRequest req;
    req.start = {-2.0, -1.5, 0.0};
    req.goal = {0.5 / std::tan(8 * kDeg) + 1.5, -1.5, 0.0};
    req.seed = seed;
    const PlanReport rep = Plan(ev, req);
    ASSERT_EQ(rep.status, PlanStatus::kFound) << "seed " << seed << ": " << rep.message;
    for (const PathState& s : rep.path)
      ASSERT_TRUE(ev->Evaluate(s.pose.x, s.pose.y, s.pose.yaw_rad).valid()) << "seed " << seed;
    planners_own += !rep.simplified;
  }
  std::printf("the planner's own path returned for %d of 8 seeds\n", planners_own);
}

}  // namespace
}  // namespace slipnav::planner
