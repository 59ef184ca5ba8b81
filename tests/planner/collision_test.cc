// Body collision: the chassis box placed on the settled support plane, FCL against the occupancy
// tree; states in collision rejected (and counted) only after every cheaper test; plans go round a
// wall; the checker gives the same answers from several threads.

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "slipnav/maps/scenes.h"
#include "slipnav/planner/body_collision.h"
#include "slipnav/planner/planning.h"

namespace slipnav::planner {
namespace {

constexpr double kDeg = slip::kPi / 180.0;

// A wall 0.5 m thick and 0.6 m high across y ∈ [−3, 0.5] at x ∈ [0.75, 1.25] on level ground (the
// two-plane scene with both planes level), cells every 5 cm: a gap for y > 0.5.
std::vector<Eigen::Vector3d> Wall(double y_max = 0.5) {
  std::vector<Eigen::Vector3d> pts;
  for (double x = 0.775; x < 1.25; x += 0.05)
    for (double y = -2.975; y < y_max; y += 0.05)
      for (double z = 0.025; z < 0.6; z += 0.05) pts.emplace_back(x, y, z);
  return pts;
}

std::shared_ptr<const maps::TerrainMap> LevelGround() {
  maps::TwoPlaneScene sc;  // both planes level: one flat floor in two halves (x < 0, x > 0)
  sc.s2 = sc.s1;
  sc.s2.pitch_rad = 1e-9;
  return std::make_shared<const maps::TerrainMap>(maps::MakeTwoPlaneScene(sc));
}

TEST(BodyCollision, BoxPoseSitsOnTheSupportPlane) {
  const BodyBox box = BodyBoxFor(slip::LazaroRobot());
  EXPECT_NEAR(box.length_m, 0.6, 1e-12);
  const BodyCollision c({}, 0.05, box);
  // A plane pitched 10° about y (normal tilted towards −x), robot heading +x: the box's z axis is
  // the normal, its x axis along the slope, its centre clearance + h/2 above the plane.
  const Eigen::Vector3d n(-std::sin(10 * kDeg), 0.0, std::cos(10 * kDeg));
  const Eigen::Isometry3d T = c.BoxPose(Eigen::Vector3d(1, 2, 3), n, 0.0);
  EXPECT_NEAR((T.linear().col(2) - n).norm(), 0.0, 1e-12);
  EXPECT_NEAR(T.linear().col(0).dot(n), 0.0, 1e-12);
  EXPECT_GT(T.linear().col(0).x(), 0.98);
  const Eigen::Vector3d rel = T.translation() - Eigen::Vector3d(1, 2, 3);
  EXPECT_NEAR(rel.dot(n), box.clearance_m + 0.5 * box.height_m, 1e-12);
  EXPECT_NEAR(rel.dot(T.linear().col(0)), box.x_offset_m, 1e-12);
  EXPECT_TRUE(T.linear().isUnitary(1e-12));
  EXPECT_GT(T.linear().determinant(), 0.0);
}

TEST(BodyCollision, BoxAgainstCellsClosedForm) {
  // One occupied cell [1.0, 1.05]³ (centre 1.025); a 0.6 × 0.398 × 0.25 box, axis-aligned.
  const BodyCollision c({Eigen::Vector3d(1.025, 1.025, 1.025)}, 0.05, BodyBoxFor(slip::LazaroRobot()));
  EXPECT_EQ(c.occupied_cells(), 1u);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  auto at = [&](double x, double y, double z) {
    T.translation() = Eigen::Vector3d(x, y, z);
    return c.InCollision(T);
  };
  EXPECT_TRUE(at(1.025, 1.025, 1.025));
  // Faces: the box reaches 0.3 along x, 0.199 along y, 0.125 along z from its centre.
  EXPECT_TRUE(at(1.0 - 0.29, 1.025, 1.025));
  EXPECT_FALSE(at(1.0 - 0.31, 1.025, 1.025));
  EXPECT_TRUE(at(1.025, 1.05 + 0.19, 1.025));
  EXPECT_FALSE(at(1.025, 1.05 + 0.21, 1.025));
  EXPECT_FALSE(at(1.025, 1.025, 1.0 - 0.13));
  // Turned 90° about z the long side runs along y.
  T.linear() = Eigen::AngleAxisd(slip::kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.025, 1.0 - 0.29, 1.025);
  EXPECT_TRUE(c.InCollision(T));
  T.translation() = Eigen::Vector3d(1.0 - 0.25, 1.025, 1.025);
  EXPECT_FALSE(c.InCollision(T));
}

TEST(BodyCollision, StatesInTheWallAreRejectedLastAndCounted) {
  PoseEvaluatorOptions opt;
  opt.collision = std::make_shared<const BodyCollision>(Wall(), 0.05, BodyBoxFor(slip::LazaroRobot()));
  const PoseEvaluator ev(LevelGround(), slip::LazaroRobot(), opt);
  EXPECT_EQ(ev.Evaluate(1.0, -1.0, 0.0).rejection, Rejection::kCollision);
  EXPECT_NEAR(ev.Evaluate(1.0, -1.0, 0.0).isg, 1.0, 1e-6);  // the slip test passed first
  EXPECT_TRUE(ev.Evaluate(-1.0, -1.0, 0.0).valid());
  EXPECT_TRUE(ev.Evaluate(1.0, 1.5, 0.0).valid());  // through the gap
  // The wall's face is the side of its first cells, x = 0.75; the box reaches 0.3 + 0.009 ahead of Oc.
  EXPECT_TRUE(ev.Evaluate(0.75 - 0.32, -1.0, 0.0).valid());
  EXPECT_EQ(ev.Evaluate(0.75 - 0.30, -1.0, 0.0).rejection, Rejection::kCollision);
  // Off the map is decided before any collision query.
  EXPECT_EQ(ev.Evaluate(40.0, 0.0, 0.0).rejection, Rejection::kOffMap);
}

TEST(BodyCollision, PlanGoesRoundTheWall) {
  PoseEvaluatorOptions opt;
  opt.collision = std::make_shared<const BodyCollision>(Wall(), 0.05, BodyBoxFor(slip::LazaroRobot()));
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
  closed.collision = std::make_shared<const BodyCollision>(Wall(3.0), 0.05, BodyBoxFor(slip::LazaroRobot()));
  req.time_s = 1.0;
  EXPECT_EQ(Plan(std::make_shared<const PoseEvaluator>(LevelGround(), slip::LazaroRobot(), closed), req).status,
            PlanStatus::kNoPath);
}

TEST(BodyCollision, SameAnswersFromSeveralThreads) {
  PoseEvaluatorOptions opt;
  opt.collision = std::make_shared<const BodyCollision>(Wall(), 0.05, BodyBoxFor(slip::LazaroRobot()));
  const PoseEvaluator ev(LevelGround(), slip::LazaroRobot(), opt);
  std::vector<std::array<double, 3>> poses;
  for (int i = 0; i < 4000; ++i) poses.push_back({-2.5 + 5.0 * (i % 97) / 97.0, -1.9 + 3.8 * (i % 89) / 89.0, i * 0.01});
  std::vector<Rejection> serial;
  for (const auto& p : poses) serial.push_back(ev.Evaluate(p[0], p[1], p[2]).rejection);
  std::vector<std::vector<Rejection>> par(4, std::vector<Rejection>(poses.size()));
  std::vector<std::thread> th;
  for (int t = 0; t < 4; ++t)
    th.emplace_back([&, t] {
      for (size_t i = 0; i < poses.size(); ++i) par[t][i] = ev.Evaluate(poses[i][0], poses[i][1], poses[i][2]).rejection;
    });
  for (auto& t : th) t.join();
  int collisions = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    collisions += serial[i] == Rejection::kCollision;
    for (int t = 0; t < 4; ++t) ASSERT_EQ(par[t][i], serial[i]) << i;
  }
  EXPECT_GT(collisions, 100);
}

}  // namespace
}  // namespace slipnav::planner

namespace slipnav::planner {
namespace {

// Issue 4 §4 (b): a lateral descent like Tab. 4 B — S1 pitched −5°, S2 rolled 6° and pitched 12°,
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

namespace slipnav::planner {
namespace {

// Two wheels plus the end effector (spec §8): the robot noses over a 0.15 m step down, front pair
// in the air, the arm lowered 5 cm below the contact plane. The chassis turns about the rear
// contact line until the end effector touches the lower level: −L sin ψ + z_e cos ψ = −h with
// L = x_r + a1 and z_e = d2 − d2c. All surfaces level and the end effector frictionless, so the
// rear pair carries a vertical force: Is = 1.
TEST(ArmSupport, StepDownOnTheRearPairAndTheEndEffector) {
  maps::TwoPlaneScene sc;  // both level; S2 (x > 0) 0.15 m lower
  sc.s2 = sc.s1;
  sc.step_m = 0.15;
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoPlaneScene(sc));
  const slip::RobotModel robot = slip::LazaroRobot();
  PoseEvaluatorOptions opt;
  // Arm stowed: the four wheels settle on the step (front pair on the lower level), pitched down by
  // atan(h / wheelbase), a front crossing.
  const PoseVerdict stowed = PoseEvaluator(map, robot, opt).Evaluate(-0.1, 0.0, 0.0);
  EXPECT_EQ(stowed.contact_case, slip::ContactCase::kFront);
  EXPECT_NEAR(stowed.robot.pitch_rad, std::atan(0.15 / robot.wheelbase_m()), 1e-9);
  opt.arm_support = slip::ArmState{0.0, robot.arm_d2c_m - 0.05};
  const PoseEvaluator ev(map, robot, opt);
  const PoseVerdict v = ev.Evaluate(-0.1, 0.0, 0.0);
  ASSERT_TRUE(v.valid()) << ToString(v.rejection) << " " << slip::ToString(v.slip.status);
  EXPECT_EQ(v.contact_case, slip::ContactCase::kTwoWheel);
  const double L = robot.x_rear_m + robot.arm_a1_m, ze = -0.05, h = 0.15;
  const double psi = std::asin(h / std::hypot(L, ze)) - std::atan2(-ze, L);  // L sin ψ − ze cos ψ = h
  EXPECT_NEAR(L * std::sin(psi) - ze * std::cos(psi), h, 1e-12);
  EXPECT_NEAR(v.robot.pitch_rad, psi, 1e-9) << "nose down by ψ (conventions.h: φ > 0)";
  EXPECT_NEAR(v.robot.roll_rad, 0.0, 1e-12);
  EXPECT_NEAR(v.isg, 1.0, 1e-9);
  ASSERT_TRUE(v.slip.two_wheel.has_value());
  EXPECT_EQ(v.slip.two_wheel->support, slip::SupportPair::kRear);
  // The front pair hangs: (x_f + x_r) sin ψ below the top, above the lower level.
  EXPECT_LT((robot.x_front_m + robot.x_rear_m) * std::sin(psi), h - opt.compliance_tol_m);
  // On level ground the lowered end effector lifts the nose: rear pair and end effector,
  // −L sin ψ + z_e cos ψ = 0, nose up (φ < 0), the front pair clear.
  const PoseVerdict flat = ev.Evaluate(-1.5, 0.0, 0.0);
  ASSERT_TRUE(flat.valid());
  EXPECT_EQ(flat.contact_case, slip::ContactCase::kTwoWheel);
  EXPECT_NEAR(flat.robot.pitch_rad, std::atan2(ze, L), 1e-9);
  EXPECT_NEAR(flat.isg, 1.0, 1e-9);
  // Arm in the contact plane (d2 = d2c): on level ground the four wheels carry the robot.
  PoseEvaluatorOptions level_arm;
  level_arm.arm_support = slip::ArmState{0.0, robot.arm_d2c_m};
  EXPECT_TRUE(PoseEvaluator(map, robot, level_arm).Evaluate(-1.5, 0.0, 0.0).single_surface);
  // Stepping up, the chassis pitched up on the step keeps the end effector above the upper level
  // (0.611 sin 20.6° − 0.05 cos 20.6° > 0.15): four wheels, a front crossing.
  maps::TwoPlaneScene up = sc;
  up.step_m = -0.15;
  const PoseEvaluator ev_up(std::make_shared<const maps::TerrainMap>(maps::MakeTwoPlaneScene(up)), robot, opt);
  const PoseVerdict vu = ev_up.Evaluate(-0.1, 0.0, 0.0);
  EXPECT_EQ(vu.contact_case, slip::ContactCase::kFront);
  EXPECT_FALSE(vu.single_surface);
}

}  // namespace
}  // namespace slipnav::planner
