// Body collision: the chassis box placed on the settled support plane, FCL against the occupancy
// tree; states in collision rejected (and counted) only after every cheaper test, with the same
// answers from several threads; two wheels plus the end effector on a step down.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>
#include <thread>

#include "slipnav/maps/sim/scenes.h"
#include "wall_scene.h"
#include "slipnav/traversability/body_collision.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::traversability {
namespace {

constexpr double kDeg = slip::kPi / 180.0;

using testing::LevelGround;
using testing::Wall;

TEST(BodyCollision, BoxPoseSitsOnTheSupportPlane) {
  const BodyBox box = BodyBoxFor(slip::LazaroRobot());
  EXPECT_NEAR(box.length_m, 0.6, 1e-12);
  const BodyCollision c(maps::OccupancyMap{0.05, {}}, box);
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
  const BodyCollision c(maps::OccupancyMap{0.05, {Eigen::Vector3d(1.025, 1.025, 1.025)}}, BodyBoxFor(slip::LazaroRobot()));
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
  opt.collision = std::make_shared<const BodyCollision>(maps::OccupancyMap{0.05, Wall()}, BodyBoxFor(slip::LazaroRobot()));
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

TEST(BodyCollision, SameAnswersFromSeveralThreads) {
  PoseEvaluatorOptions opt;
  opt.collision = std::make_shared<const BodyCollision>(maps::OccupancyMap{0.05, Wall()}, BodyBoxFor(slip::LazaroRobot()));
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


// The separating-axis theorem for a box (rotation R) and axis-aligned cubes, all 15 axes: the
// candidate axes of one box pose, then the signed gap along the best one (> 0: disjoint, < 0:
// overlapping), an oracle independent of FCL and of the broad phase.
std::vector<Eigen::Vector3d> SeparatingAxes(const Eigen::Matrix3d& R) {
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(R.col(i));
    axes.push_back(Eigen::Vector3d::Unit(i));
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d c = R.col(i).cross(Eigen::Vector3d::Unit(j));
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  }
  return axes;
}

double BoxCubeGap(const std::vector<Eigen::Vector3d>& axes, const Eigen::Isometry3d& T, const Eigen::Vector3d& half,
                  const Eigen::Vector3d& cube_centre, double cube_half) {
  double gap = -1e9;
  for (const auto& a : axes) {
    const double ra = (T.linear().transpose() * a).cwiseAbs().dot(half), rb = a.cwiseAbs().sum() * cube_half;
    gap = std::max(gap, std::abs((cube_centre - T.translation()).dot(a)) - ra - rb);
  }
  return gap;
}

TEST(BodyCollision, AgreesWithTheSeparatingAxesOfEveryCell) {
  // Clusters of cells (boulders, posts, a low slab) and random box poses round them, tilted up to
  // 30°: every answer equals the exact box-against-cubes test over all cells, where the box is
  // farther than 0.1 mm from touching.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double res = 0.05;
  std::vector<Eigen::Vector3d> cells;
  for (int k = 0; k < 40; ++k) {
    const int cx = static_cast<int>(u(rng) * 80) - 40, cy = static_cast<int>(u(rng) * 80) - 40;
    const int sx = 1 + static_cast<int>(u(rng) * 6), sy = 1 + static_cast<int>(u(rng) * 6), sz = 1 + static_cast<int>(u(rng) * 8);
    const int z0 = static_cast<int>(u(rng) * 6) - 3;
    for (int i = 0; i < sx; ++i)
      for (int j = 0; j < sy; ++j)
        for (int l = 0; l < sz; ++l)
          if (u(rng) < 0.7) cells.emplace_back((cx + i + 0.5) * res, (cy + j + 0.5) * res, (z0 + l + 0.5) * res);
  }
  const BodyBox box = BodyBoxFor(slip::LazaroRobot());
  const BodyCollision c(maps::OccupancyMap{res, cells}, box);
  const Eigen::Vector3d half(0.5 * box.length_m, 0.5 * box.width_m, 0.5 * box.height_m);
  int hits = 0, misses = 0, checked = 0;
  for (int q = 0; q < 20000; ++q) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, 0.0).normalized();
    T.linear() = (Eigen::AngleAxisd(2 * slip::kPi * u(rng), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(30 * kDeg * u(rng), axis)).toRotationMatrix();
    T.translation() = Eigen::Vector3d(4.4 * u(rng) - 2.2, 4.4 * u(rng) - 2.2, 0.8 * u(rng) - 0.3);
    const std::vector<Eigen::Vector3d> axes = SeparatingAxes(T.linear());
    double gap = 1e9;
    for (const auto& p : cells)
      if ((p - T.translation()).norm() < half.norm() + res)  // farther cells cannot touch the box
        gap = std::min(gap, BoxCubeGap(axes, T, half, p, 0.5 * res));
    if (std::abs(gap) < 1e-4) continue;
    ++checked;
    const bool expected = gap < 0.0;
    (expected ? hits : misses) += 1;
    ASSERT_EQ(c.InCollision(T), expected) << "query " << q << ", gap " << gap << " m";
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
  EXPECT_GT(checked, 19000);
}


// Two wheels plus the end effector (slip-model.md §8): the robot noses over a 0.15 m step down, front pair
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
}  // namespace slipnav::traversability
