// Poses over analytic scenes against their ground truth: the settled chassis, the slip core's
// case, the slope-only baseline, the contact-set margin, model failures, thread safety.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <set>
#include <thread>

#include <Eigen/Dense>

#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/maps/sim/scenes.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::traversability {
namespace {

constexpr double kDeg = slip::kPi / 180.0;

std::shared_ptr<const PoseEvaluator> RampEvaluator(double slope_deg, PoseEvaluatorOptions opt = {}) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeRampScene(slope_deg * kDeg, 2.0, 0.6));
  return std::make_shared<const PoseEvaluator>(map, slip::LazaroRobot(), opt);
}

TEST(PoseEvaluator, LevelGroundIsFullGripInEveryHeading) {
  const auto ev = RampEvaluator(12);
  for (double yaw = -170; yaw <= 180; yaw += 10) {
    const PoseVerdict v = ev->Evaluate(-1.5, 0.3, yaw * kDeg);
    ASSERT_TRUE(v.valid()) << ToString(v.rejection);
    EXPECT_TRUE(v.single_surface);
    EXPECT_EQ(v.isg, 1.0);
  }
}

TEST(PoseEvaluator, OnTheRampTheSinglePlaneClosedForm) {
  const auto ev = RampEvaluator(12);
  const double expected = 1.0 - std::tan(12 * kDeg) / 0.6;  // slip-model.md I4
  for (double yaw : {0.0, 30.0, 90.0, 150.0, 180.0, -100.0}) {
    const PoseVerdict v = ev->Evaluate(1.0, 0.0, yaw * kDeg);
    ASSERT_TRUE(v.single_surface) << yaw;
    ASSERT_TRUE(v.slip.ok()) << yaw << " " << slip::ToString(v.slip.status);
    EXPECT_NEAR(v.isg, expected, 1e-9) << yaw;
  }
  // Facing up the ramp the robot is pitched nose up by the slope (φ < 0, conventions.h).
  EXPECT_NEAR(ev->Evaluate(1.0, 0.0, 0.0).robot.pitch_rad, -12 * kDeg, 1e-12);
  EXPECT_NEAR(ev->Evaluate(1.0, 0.0, 90 * kDeg).robot.roll_rad, -12 * kDeg, 1e-12);  // rises to the right
}

// The slope-only baseline agrees with the slip index where the slip index is the single-plane
// closed form, and tests nothing else.
TEST(PoseEvaluator, SlopeOnlyBaseline) {
  PoseEvaluatorOptions opt;
  opt.slope_only = true;
  const auto slope = RampEvaluator(12, opt), full = RampEvaluator(12);
  EXPECT_NEAR(slope->Evaluate(1.0, 0.0, 0.3).isg, full->Evaluate(1.0, 0.0, 0.3).isg, 1e-9);
  EXPECT_EQ(slope->Evaluate(-1.5, 0.0, 0.0).isg, 1.0);
  EXPECT_EQ(RampEvaluator(26, opt)->Evaluate(1.0, 0.0, 0.0).rejection, Rejection::kBelowThreshold);
  EXPECT_FALSE(slope->Evaluate(1.0, 0.0, 0.3).slip.four_wheel.has_value());  // the slip core never ran
}

TEST(PoseEvaluator, CrossingTheFootOfTheRamp) {
  const auto ev = RampEvaluator(12);
  // Heading +x with the front pair on the ramp and the rear pair on the ground: a front crossing.
  const PoseVerdict front = ev->Evaluate(0.0, 0.0, 0.0);
  ASSERT_TRUE(front.valid()) << ToString(front.rejection);
  EXPECT_EQ(front.contact_case, slip::ContactCase::kFront);
  EXPECT_EQ(front.wheel_surface[0], 1);  // FL on the ramp
  EXPECT_EQ(front.wheel_surface[2], 0);  // RL on the ground
  // The chassis rests on both: pitch = −atan(z_front / wheelbase).
  const double z_front = 0.209 * std::tan(12 * kDeg);
  EXPECT_NEAR(front.robot.pitch_rad, -std::atan(z_front / 0.400), 1e-12);
  // Heading +y: the right pair is on the ramp — the paper's lateral crossing.
  const PoseVerdict lateral = ev->Evaluate(0.0, 0.0, 90 * kDeg);
  ASSERT_TRUE(lateral.valid()) << ToString(lateral.rejection);
  EXPECT_EQ(lateral.contact_case, slip::ContactCase::kRight);
  // Heading 45°, placed so that only the front-right wheel is on the ramp: a diagonal split.
  EXPECT_EQ(ev->Evaluate(-0.2, 0.0, -45 * kDeg).rejection, Rejection::kUnsupportedSplit);
  // Outside the map.
  EXPECT_EQ(ev->Evaluate(-2.9, 0.0, 0.0).rejection, Rejection::kOffMap);
}

// Crossing the foot of the ramp slightly off square: the two front wheels reach the edge
// y_t·tan(angle) apart. Within edge_snap_m (5 cm) that is still the paper's front crossing;
// far off square the robot passes through a diagonal split, which the model does not cover.
TEST(PoseEvaluator, CrossingAnEdgeOffSquare) {
  const auto ev = RampEvaluator(12);
  // Counts the poses along the crossing that the model does not cover (a split it has no case for,
  // or a wheel in the air: the chassis on three wheels); any other rejection fails the test.
  auto uncovered = [&](double yaw_deg) {
    int n = 0;
    for (double x = -0.6; x <= 0.6; x += 0.005) {
      const PoseVerdict v = ev->Evaluate(x, 0.0, yaw_deg * kDeg);
      if (v.rejection == Rejection::kUnsupportedSplit || v.rejection == Rejection::kLiftedWheel) ++n;
      else if (!v.valid()) ADD_FAILURE() << "yaw " << yaw_deg << ", x " << x << ": " << ToString(v.rejection);
    }
    return n;
  };
  EXPECT_EQ(uncovered(0.0), 0);
  EXPECT_EQ(uncovered(10.0), 0);  // the front wheels reach the edge 0.398·tan 10° = 7 cm apart: within the snap
  EXPECT_GT(uncovered(40.0), 0);  // 33 cm apart: the robot passes through poses the model does not cover
  // Without snapping, any angle off square passes through a diagonal split.
  PoseEvaluatorOptions strict;
  strict.edge_snap_m = 0.0;
  const auto ev0 = RampEvaluator(12, strict);
  bool split = false;
  for (double x = -0.6; x <= 0.6; x += 0.002)
    split |= ev0->Evaluate(x, 0.0, 3 * kDeg).rejection == Rejection::kUnsupportedSplit;
  EXPECT_TRUE(split);
}

// The contact-set margin (Model::kContactSet) evaluates what the paper's cases do not, and every
// other state too: a split along a diagonal of one tilted plane (two coplanar surfaces with the
// same μs) is the single-plane closed form, 1 − tan θ/μs, whichever wheels stand on which part.
TEST(PoseEvaluator, ContactSetEvaluatesADiagonalSplit) {
  const double theta = 14 * kDeg;
  const Eigen::Vector3d n = slip::NormalInWorld({0.3 * theta, 0.95 * theta});
  const double tilt = std::acos(n.z());
  std::vector<maps::PlanarSurface> parts(2);
  // Below and above the line y = x.
  const std::vector<std::vector<Eigen::Vector2d>> polys = {{{-3, -3}, {3, -3}, {3, 3}}, {{-3, -3}, {3, 3}, {-3, 3}}};
  for (int k = 0; k < 2; ++k) {
    parts[k].n_W = n;
    parts[k].mu_s = 0.7;
    for (const auto& q : polys[k]) parts[k].boundary_W.push_back({q.x(), q.y(), parts[k].HeightAt(q.x(), q.y())});
  }
  auto map = std::make_shared<const maps::TerrainMap>(parts, std::vector<maps::Edge>{}, std::vector<maps::SurfacePair>{});
  PoseEvaluatorOptions strict;
  strict.edge_snap_m = 0.0;
  // Heading +x at the origin: FL, FR and RR below the line, RL above it.
  const PoseVerdict paper = PoseEvaluator(map, slip::LazaroRobot(), strict).Evaluate(0.0, 0.0, 0.0);
  EXPECT_EQ(paper.rejection, Rejection::kUnsupportedSplit);
  PoseEvaluatorOptions with_sets = strict;
  with_sets.model = Model::kContactSet;
  const PoseEvaluator ev(map, slip::LazaroRobot(), with_sets);
  int general = 0;
  for (double yaw_deg = -180.0; yaw_deg < 180.0; yaw_deg += 10.0) {
    const PoseVerdict v = ev.Evaluate(0.05, -0.02, yaw_deg * kDeg);
    ASSERT_TRUE(v.valid()) << yaw_deg << ": " << ToString(v.rejection);
    EXPECT_NEAR(v.isg, 1.0 - std::tan(tilt) / 0.7, 1e-6) << yaw_deg;
    if (v.contact_set) ++general;
  }
  EXPECT_EQ(general, 36);  // every heading by the margin, pair splits included
}

// On the ramp's foot the robot passes through diagonal splits and three-wheel rests (a wheel in
// the air) when it crosses far off square: with the contact-set margin none is rejected for it,
// every one is balanced, and some rest on three wheels.
TEST(PoseEvaluator, ContactSetEvaluatesTheCrossingFarOffSquare) {
  PoseEvaluatorOptions opt;
  opt.model = Model::kContactSet;
  const auto ev = RampEvaluator(12, opt);
  int three = 0, general = 0;
  for (double x = -0.6; x <= 0.6; x += 0.005) {
    const PoseVerdict v = ev->Evaluate(x, 0.0, 40 * kDeg);
    EXPECT_NE(v.rejection, Rejection::kUnsupportedSplit) << x;
    EXPECT_NE(v.rejection, Rejection::kLiftedWheel) << x;
    EXPECT_TRUE(v.valid()) << x << ": " << ToString(v.rejection);
    if (!v.contact_set) continue;
    ++general;
    EXPECT_LT(v.contact_set->residual_N, 1e-6 * 255.1) << x;
    // The ramp is 12° with μs 0.6: no rest can need less friction than the ground alone (0) or
    // more than the ramp alone needs, 1 − tan 12°/0.6 = 0.646 ≤ margin.
    EXPECT_GE(v.isg, 1.0 - std::tan(12 * kDeg) / 0.6 - 1e-6) << x << [&] {
      std::string d = " rho " + std::to_string(v.contact_set->rho.value_or(-1)) + " robot " + std::to_string(v.robot.roll_rad / kDeg) + " " + std::to_string(v.robot.pitch_rad / kDeg) + " touch";
      for (int w = 0; w < 4; ++w) d += " " + std::to_string(v.wheel_touching[w]) + "/" + std::to_string(v.wheel_surface[w]);
      for (size_t i = 0; i < v.contact_set->force_N.size(); ++i) d += "\n f " + std::to_string(v.contact_set->force_N[i].x()) + " " + std::to_string(v.contact_set->force_N[i].y()) + " " + std::to_string(v.contact_set->force_N[i].z()) + " frac " + std::to_string(v.contact_set->fraction[i]);
      return d;
    }();
    EXPECT_LE(v.isg, 1.0) << x;
    if (std::count(v.wheel_touching.begin(), v.wheel_touching.end(), false) == 1) ++three;
  }
  EXPECT_GT(general, 10);
  EXPECT_GT(three, 0);
}

// Which wheels carry load is decided by the statics of compliant contacts (docs/contact-margin.md
// G9). Crossing the ramp's foot 40° off square, the four wheels' ground (from the map's heights at
// the wheels, worked out here) is twisted out of a plane by up to centimetres: with soft contacts
// (1 m under a quarter of the weight) the chassis stands on all four wherever the ground is within
// the compliance tolerance of a plane (beyond it, the rigid triples count too); with stiff
// ones (10 µm) on three wherever the ground is more than 1 mm out of a plane, and on four where all
// four wheels stand on one plane; with the heights uncertain by 5 mm the lowest margin of the rests
// within reach counts, never above the nominal rest's and below it somewhere.
TEST(PoseEvaluator, ContactSetDecidesLiftedWheelsByStatics) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeRampScene(12 * kDeg, 2.0, 0.6));
  const slip::RobotModel robot = slip::LazaroRobot();
  const auto evaluator = [&](double deflection_m, double uncertainty_m) {
    PoseEvaluatorOptions opt;
    opt.model = Model::kContactSet;
    opt.contact_deflection_m = deflection_m;
    opt.height_uncertainty_m = uncertainty_m;
    return PoseEvaluator(map, robot, opt);
  };
  const PoseEvaluator soft = evaluator(1.0, 0.0), stiff = evaluator(1e-5, 0.0), unsure = evaluator(1e-5, 0.005);
  const double yaw = 40 * kDeg, c = std::cos(yaw), s = std::sin(yaw), half = 0.5 * robot.track_m;
  const double cx[4] = {robot.x_front_m, robot.x_front_m, -robot.x_rear_m, -robot.x_rear_m};
  const double cy[4] = {half, -half, half, -half};
  int twisted = 0, planar = 0, lower = 0, soft_four = 0;
  for (double x = -0.6; x <= 0.6; x += 0.01) {
    // The ground's twist: the four heights' distance from their least-squares plane (one number
    // for a parallelogram: all four are equally far, in alternating signs).
    Eigen::Matrix<double, 4, 3> a;
    Eigen::Vector4d z;
    std::set<maps::SurfaceId> surfaces;
    for (int w = 0; w < 4; ++w) {
      const double px = x + c * cx[w] - s * cy[w], py = s * cx[w] + c * cy[w];
      a.row(w) << 1.0, px, py;
      z[w] = *map->HeightAt(px, py);
      surfaces.insert(map->SurfaceAt(px, py));
    }
    const double twist = (a * a.colPivHouseholderQr().solve(z) - z).cwiseAbs().maxCoeff();
    const PoseVerdict vs = soft.Evaluate(x, 0.0, yaw), vk = stiff.Evaluate(x, 0.0, yaw), vu = unsure.Evaluate(x, 0.0, yaw);
    if (vs.contact_set && twist < PoseEvaluatorOptions{}.compliance_tol_m) {
      ++soft_four;
      EXPECT_EQ(std::count(vs.wheel_touching.begin(), vs.wheel_touching.end(), true), 4) << x;
    }
    if (!vk.contact_set) continue;
    const auto on = std::count(vk.wheel_touching.begin(), vk.wheel_touching.end(), true);
    if (twist > 1e-3) {
      ++twisted;
      EXPECT_EQ(on, 3) << x << ": twist " << twist;
    }
    if (surfaces.size() == 1) {
      ++planar;
      EXPECT_EQ(on, 4) << x;
    }
    ASSERT_TRUE(vu.contact_set) << x;
    EXPECT_LE(vu.isg, vk.isg + 1e-9) << x;
    lower += vu.isg < vk.isg - 1e-6;
  }
  EXPECT_GT(soft_four, 40);
  EXPECT_GT(twisted, 20);
  EXPECT_GT(planar, 20);
  EXPECT_GT(lower, 0);
  std::printf("soft: %d states on four; stiff: %d twisted on three, %d planar on four; %d lower with the heights uncertain\n",
              soft_four, twisted, planar, lower);
}

// Along a motion over the ramp's foot, 1 cm and 0.2° a step, far off square (four wheels on two
// planes, diagonal splits, three-wheel rests): each state evaluated from the one before gives the
// verdict of its cold evaluation, Isg to 1e-8, and most of them without an interior-point solve
// (by the polish from the previous state, or in closed form on one plane).
TEST(PoseEvaluator, EvaluateNearGivesTheColdVerdictAlongAMotion) {
  PoseEvaluatorOptions opt;
  opt.model = Model::kContactSet;
  const auto ev = RampEvaluator(12, opt);
  PoseVerdict prev;
  int states = 0, polish_alone = 0, three = 0;
  for (int i = 0; i <= 120; ++i) {
    const double x = -0.6 + 0.01 * i, yaw = (40.0 + 0.2 * i) * kDeg;
    const PoseVerdict cold = ev->Evaluate(x, 0.0, yaw);
    const PoseVerdict near = ev->EvaluateNear(x, 0.0, yaw, prev);
    ASSERT_EQ(near.rejection, cold.rejection) << x;
    EXPECT_NEAR(near.isg, cold.isg, 1e-8) << x;
    EXPECT_EQ(near.wheel_touching, cold.wheel_touching) << x;
    if (near.contact_set && i > 0) {
      ++states;
      polish_alone += (near.contact_set->polished || near.contact_set->single_plane) && near.contact_set->outer_steps == 0;
      three += std::count(near.wheel_touching.begin(), near.wheel_touching.end(), false) == 1;
    }
    prev = near;
  }
  EXPECT_GT(states, 100);
  EXPECT_GT(three, 0);
  EXPECT_GT(polish_alone, states / 2);
}

TEST(PoseEvaluator, TooSteepIsBelowThreshold) {
  const auto ev = RampEvaluator(26);  // tan 26° / 0.6 = 0.81: Isg 0.19
  const PoseVerdict v = ev->Evaluate(1.0, 0.0, 0.0);
  EXPECT_EQ(v.rejection, Rejection::kBelowThreshold);
  EXPECT_NEAR(v.isg, 1.0 - std::tan(26 * kDeg) / 0.6, 1e-9);
}

TEST(PoseEvaluator, ModelFailuresAreUnsafe) {
  // Exactly on the blind line of the paper's sum (slip-model.md I12) the model is degenerate: rejected.
  const double alpha = 14 * kDeg, phi = std::atan(std::sin(alpha));
  const Eigen::Vector3d n = slip::NormalInWorld({alpha, phi});
  maps::PlanarSurface s;
  s.n_W = n;
  s.boundary_W = {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0}};
  for (auto& p : s.boundary_W) p.z() = s.HeightAt(p.x(), p.y());
  auto map = std::make_shared<const maps::TerrainMap>(std::vector<maps::PlanarSurface>{s}, std::vector<maps::Edge>{},
                                                      std::vector<maps::SurfacePair>{});
  const PoseEvaluator ev(map, slip::LazaroRobot());
  const PoseVerdict v = ev.Evaluate(0.0, 0.0, 0.0);
  EXPECT_EQ(v.rejection, Rejection::kModelFailure);
  EXPECT_EQ(v.isg, 0.0);
  EXPECT_EQ(ev.Check(0.0, 0.0, 0.0), Rejection::kModelFailure);  // the validity check's question too
}

// A tall robot (CoG 0.35 m up) across a grippy side slope (μs 1.5): the slip index is far above its
// threshold, but the weight's line nears the downhill wheels. The tip-over margin is the closed
// form (atan((y_t/2)/z_g) − α) / atan((x_f − x_g)/z_g) (the front axle is the critical axis on the
// level), and below the threshold the state is rejected as tip_over, the bound named.
TEST(PoseEvaluator, TipOverBoundsATallRobotOnAGrippySideSlope) {
  slip::RobotModel robot = slip::LazaroRobot();
  robot.cog.kd_m = 0.35;
  const double zg = robot.cog.kc * robot.arm_d2c_m + robot.cog.kd_m, xg = robot.cog.ka_m + robot.cog.kr_m;
  const double level = std::atan((robot.x_front_m - xg) / zg);
  for (const double alpha_deg : {24.0, 28.0}) {
    SCOPED_TRACE(alpha_deg);
    const double alpha = alpha_deg * kDeg;
    maps::PlanarSurface s;
    s.n_W = slip::NormalInWorld({alpha, 0.0});
    s.mu_s = 1.5;
    s.boundary_W = {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0}};
    for (auto& p : s.boundary_W) p.z() = s.HeightAt(p.x(), p.y());
    auto map = std::make_shared<const maps::TerrainMap>(std::vector<maps::PlanarSurface>{s}, std::vector<maps::Edge>{},
                                                        std::vector<maps::SurfacePair>{});
    const double margin = (std::atan(0.5 * robot.track_m / zg) - alpha) / level;
    const PoseVerdict v = PoseEvaluator(map, robot).Evaluate(0.0, 0.0, 0.0);
    ASSERT_TRUE(v.tip.has_value());
    EXPECT_NEAR(v.tip->margin, margin, 1e-9);
    EXPECT_NEAR(v.isg, 1.0 - std::tan(alpha) / 1.5, 1e-9);  // I4: no danger of sliding
    EXPECT_EQ(v.bound, Bound::kTipOver);
    EXPECT_EQ(v.rejection, margin < 0.2 ? Rejection::kTipOver : Rejection::kNone);
    PoseEvaluatorOptions report_only;
    report_only.tip_threshold = -1.0;
    const PoseVerdict r = PoseEvaluator(map, robot, report_only).Evaluate(0.0, 0.0, 0.0);
    EXPECT_TRUE(r.valid());
    EXPECT_NEAR(r.tip->margin, margin, 1e-9);
  }
}

// Two rectangles x ∈ [−2, 0] and [gap, 2] of the plane through the origin with normal n, lowered
// by `drop` for the second; y ∈ [−2, 2].
std::shared_ptr<const maps::TerrainMap> TwoPiecesOfAPlane(const Eigen::Vector3d& n, double gap, double drop) {
  std::vector<maps::PlanarSurface> pieces(2);
  for (int k = 0; k < 2; ++k) {
    maps::PlanarSurface& s = pieces[k];
    s.n_W = n;
    s.offset_m = k == 1 ? drop * n.z() : 0.0;
    const double x0 = k == 0 ? -2.0 : gap, x1 = k == 0 ? 0.0 : 2.0;
    s.boundary_W = {{x0, -2, 0}, {x1, -2, 0}, {x1, 2, 0}, {x0, 2, 0}};
    for (auto& p : s.boundary_W) p.z() = s.HeightAt(p.x(), p.y());
  }
  return std::make_shared<const maps::TerrainMap>(pieces, std::vector<maps::Edge>{}, std::vector<maps::SurfacePair>{});
}

// A wheel over a gap narrower than bridge_gap_m between two parts of one plane stands on it: the
// pose is the single-plane closed form; a wider gap, a step between the parts, or no bridging
// leaves the wheel over the gap.
TEST(PoseEvaluator, AWheelSpansANarrowGapInOnePlane) {
  const double theta = 10 * kDeg;  // rising towards +y, so that both pieces are one tilted plane
  const Eigen::Vector3d n(0.0, -std::sin(theta), std::cos(theta));
  const slip::RobotModel robot = slip::LazaroRobot();
  const double x = 0.025 - robot.x_front_m;  // the front wheels in the middle of a 5 cm gap
  const PoseEvaluator bridged(TwoPiecesOfAPlane(n, 0.05, 0.0), robot);
  const PoseVerdict v = bridged.Evaluate(x, 0.0, 0.0);
  ASSERT_TRUE(v.valid()) << ToString(v.rejection);
  // Front wheels on the far piece, rear on the near one: two surfaces of one plane, whose index is
  // the single-plane closed form (slip-model.md I4).
  EXPECT_NEAR(v.isg, 1.0 - std::tan(theta) / 0.6, 1e-9);
  EXPECT_EQ(PoseEvaluator(TwoPiecesOfAPlane(n, 0.2, 0.0), robot).Evaluate(x + 0.075, 0.0, 0.0).rejection,
            Rejection::kWheelOverGap);  // a 20 cm gap, the wheels in its middle
  EXPECT_EQ(PoseEvaluator(TwoPiecesOfAPlane(n, 0.05, 0.03), robot).Evaluate(x, 0.0, 0.0).rejection,
            Rejection::kWheelOverGap);  // a 3 cm step down across the gap
  PoseEvaluatorOptions off;
  off.bridge_gap_m = 0.0;
  EXPECT_EQ(PoseEvaluator(TwoPiecesOfAPlane(n, 0.05, 0.0), robot, off).Evaluate(x, 0.0, 0.0).rejection,
            Rejection::kWheelOverGap);
}

// The checker is called from several threads by OMPL's parallel planners: same answers.
TEST(PoseEvaluator, ThreadSafe) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoRampScene());
  const PoseEvaluator ev(map, slip::LazaroRobot());
  std::vector<std::array<double, 3>> poses;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-2.5, 7.0), uy(-2.8, 2.8), ut(-slip::kPi, slip::kPi);
  for (int i = 0; i < 4000; ++i) poses.push_back({ux(rng), uy(rng), ut(rng)});
  std::vector<double> serial;
  for (const auto& p : poses) serial.push_back(ev.Evaluate(p[0], p[1], p[2]).isg);
  std::vector<std::vector<double>> par(4, std::vector<double>(poses.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (size_t i = 0; i < poses.size(); ++i) {
        const size_t k = (i * 7 + static_cast<size_t>(t) * 1013) % poses.size();
        par[t][k] = ev.Evaluate(poses[k][0], poses[k][1], poses[k][2]).isg;
      }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(par[t], serial);
}


// The hoisted slip evaluators and tip-over margins a thread keeps between states are shared by
// the states that have the same input only: evaluators of different models and robots, queried
// in turn on one thread, give what each gives alone on a thread of its own (in another order), and
// an evaluator made where a destroyed one lay does not see the other's.
TEST(PoseEvaluator, WorkKeptBetweenStatesNeverCrossesEvaluators) {
  auto map = std::make_shared<const maps::TerrainMap>(maps::MakeTwoRampScene());
  slip::RobotModel tall = slip::LazaroRobot();
  tall.cog.kd_m += 0.3;  // a higher CoG: other tip-over margins
  PoseEvaluatorOptions mech;
  mech.model = Model::kMechanics;
  const std::vector<PoseEvaluator> evs{PoseEvaluator(map, slip::LazaroRobot()), PoseEvaluator(map, slip::LazaroRobot(), mech),
                                       PoseEvaluator(map, tall)};
  // Cells of the ramps at 16 headings (states of one plane at one heading, again and again).
  std::vector<std::array<double, 3>> poses;
  for (double x = -1.0; x < 6.0; x += 0.25)
    for (double y = -2.0; y < 2.0; y += 0.5)
      for (int k = 0; k < 16; ++k) poses.push_back({x, y, 2.0 * slip::kPi * k / 16});
  struct Seen {
    double isg, tip, is1;
    Rejection rejection;
    bool operator==(const Seen& o) const {
      return std::memcmp(this, &o, sizeof(double) * 3) == 0 && rejection == o.rejection;
    }
  };
  const auto seen = [](const PoseVerdict& v) {
    return Seen{v.isg, v.tip ? v.tip->margin : -1.0, v.slip.Is1.value_or(-1.0), v.rejection};
  };
  std::vector<std::vector<Seen>> alone(evs.size(), std::vector<Seen>(poses.size()));
  for (size_t e = 0; e < evs.size(); ++e)
    std::thread([&, e] {
      for (size_t i = poses.size(); i-- > 0;) alone[e][i] = seen(evs[e].Evaluate(poses[i][0], poses[i][1], poses[i][2]));
    }).join();
  int differ = 0;  // the evaluators do disagree on some states
  for (size_t i = 0; i < poses.size(); ++i) {
    for (size_t e = 0; e < evs.size(); ++e)
      ASSERT_TRUE(seen(evs[e].Evaluate(poses[i][0], poses[i][1], poses[i][2])) == alone[e][i]) << "evaluator " << e << " pose " << i;
    differ += !(alone[0][i] == alone[1][i]) + !(alone[0][i] == alone[2][i]);
  }
  EXPECT_GT(differ, 100);
  // A fresh evaluator of the mechanics model after the paper model's own was destroyed.
  { const PoseEvaluator gone(map, slip::LazaroRobot()); for (const auto& p : poses) gone.Evaluate(p[0], p[1], p[2]); }
  const PoseEvaluator fresh(map, slip::LazaroRobot(), mech);
  for (size_t i = 0; i < poses.size(); ++i) ASSERT_TRUE(seen(fresh.Evaluate(poses[i][0], poses[i][1], poses[i][2])) == alone[1][i]) << i;
}

// One plane through the origin with normal n and friction μs, 6 m × 6 m.
std::shared_ptr<const maps::TerrainMap> OnePlane(const Eigen::Vector3d& n, double mu_s) {
  maps::PlanarSurface s;
  s.n_W = n.normalized();
  s.mu_s = mu_s;
  s.boundary_W = {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0}};
  for (auto& p : s.boundary_W) p.z() = s.HeightAt(p.x(), p.y());
  return std::make_shared<const maps::TerrainMap>(std::vector<maps::PlanarSurface>{s}, std::vector<maps::Edge>{},
                                                  std::vector<maps::SurfacePair>{});
}

// Check, the validity check's question, gives Evaluate's rejection on every state: on planes whose
// I4 closed form or tip-over bound lies on, just off and far off the thresholds, on the generated
// scenes' maps, for the paper's model (which Check decides by closed forms on one plane), the
// mechanics model, the contact-set margin, the slope-only baseline and a tall robot.
TEST(PoseEvaluator, CheckGivesEvaluatesRejection) {
  slip::RobotModel tall = slip::LazaroRobot();
  tall.cog.kd_m = 0.35;
  const slip::RobotModel lazaro = slip::LazaroRobot();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int states = 0, valid = 0, near_isg = 0, near_tip = 0;
  const auto compare = [&](const PoseEvaluator& ev, const std::vector<std::array<double, 3>>& poses) {
    for (const auto& p : poses) {
      const PoseVerdict v = ev.Evaluate(p[0], p[1], p[2]);
      ASSERT_EQ(ToString(ev.Check(p[0], p[1], p[2])), ToString(v.rejection))
          << "pose " << p[0] << " " << p[1] << " " << p[2] << " isg " << v.isg << " tip "
          << (v.tip ? v.tip->margin : -1.0);
      ++states;
      valid += v.valid();
      near_isg += v.slip.ok() && std::abs(v.isg - ev.options().isg_threshold) < 1e-5;
      near_tip += v.tip && std::abs(v.tip->margin - ev.options().tip_threshold) < 1e-5;
    }
  };
  // Planes: inclination 0–36°, every heading; the thresholds at the plane's closed forms for a
  // robot facing down its fall line (where the tip-over bound is the margin: the front axle is the
  // critical axis on the level), and 1e-9, 1e-7, 1e-6 and 1e-2 either side of them.
  for (int k = 0; k < 24; ++k) {
    const double theta = (k == 0 ? 0.0 : 36.0 * u(rng)) * kDeg, az = 2.0 * slip::kPi * u(rng);
    const double mu = 0.5 + u(rng);
    const Eigen::Vector3d n(std::sin(theta) * std::cos(az), std::sin(theta) * std::sin(az), std::cos(theta));
    const auto map = OnePlane(n, mu);
    const slip::RobotModel& robot = k % 2 ? tall : lazaro;
    const double zg = robot.cog.kc * robot.arm_d2c_m + robot.cog.kd_m, xg = robot.cog.ka_m + robot.cog.kr_m;
    const double level = std::atan((robot.x_front_m - xg) / zg);
    const double closed = std::max(0.0, 1.0 - std::tan(theta) / mu), bound = 1.0 - theta / level;
    std::vector<std::array<double, 3>> poses;
    for (int h = 0; h < 64; ++h) poses.push_back({0.3 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5), 2.0 * slip::kPi * h / 64});
    poses.push_back({0.0, 0.0, az + slip::kPi});  // facing down the fall line
    for (const double d : {0.0, 1e-9, -1e-9, 1e-7, -1e-7, 1e-6, -1e-6, 1e-2, -1e-2}) {
      PoseEvaluatorOptions at_isg, at_tip;
      at_isg.isg_threshold = std::clamp(closed + d, 0.0, 1.0);
      at_tip.tip_threshold = bound + d;
      compare(PoseEvaluator(map, robot, at_isg), poses);
      compare(PoseEvaluator(map, robot, at_tip), poses);
    }
  }
  // The generated scenes' maps, random poses, several models and thresholds.
  std::vector<PoseEvaluatorOptions> options(6);
  options[1].isg_threshold = 0.6;
  options[2].tip_threshold = 0.7;
  options[3].model = Model::kMechanics;
  options[4].model = Model::kContactSet;
  options[5].slope_only = true;
  for (const char* name : {"two-ramp", "ridge", "valley", "step", "fig9-oblique"}) {
    SCOPED_TRACE(name);
    const auto map = std::make_shared<const maps::TerrainMap>(maps::MakeGeneratedScene(name).truth);
    std::vector<std::array<double, 3>> poses;
    const Eigen::Vector2d lo = map->min_xy(), hi = map->max_xy();
    for (int i = 0; i < 1500; ++i)
      poses.push_back({lo.x() + (hi.x() - lo.x()) * u(rng), lo.y() + (hi.y() - lo.y()) * u(rng), 2.0 * slip::kPi * u(rng)});
    for (const auto& opt : options)
      for (const slip::RobotModel& robot : {lazaro, tall}) compare(PoseEvaluator(map, robot, opt), poses);
  }
  // The states asked cover both verdicts and the thresholds' neighbourhoods.
  EXPECT_GT(valid, 20000);
  EXPECT_GT(states - valid, 20000);
  EXPECT_GT(near_isg, 200);
  EXPECT_GT(near_tip, 200);
  EXPECT_EQ(states, 118080);
}

}  // namespace
}  // namespace slipnav::traversability
