// The general contact-set margin (contact_margin.h, docs/contact-margin.md). Expected values from
// closed forms (one plane: ρ* = tan θ / μs; three wheels: the support triangle), from the paper's
// and the mechanics model's independent solutions (bounds both ways), from equilibrium residuals
// computed here, and — for optimality — from CVXOPT (contact_margin_reference.py).

#include "slipnav/slip/contact_margin.h"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

#include "test_util.h"

namespace slipnav::slip {
namespace {

using testing::Deg;

// A robot standing with its own attitude on one plane (so §3.2 shifts vanish).
RobotContactState OnOnePlane(const Attitude& a, double mu_s) {
  RobotContactState st;
  st.robot_attitude = a;
  for (auto& w : st.wheel_surface) w = Surface{a, mu_s};
  return st;
}

// Forces at the solution balance the load, stay in their cones at ρ*, and push.
void ExpectBalanced(const ContactMarginInput& in, const ContactMarginResult& r) {
  ASSERT_TRUE(r.ok()) << r.message;
  Eigen::Vector3d F = in.force_N, M = in.moment_Nm;
  for (size_t i = 0; i < in.contacts.size(); ++i) {
    const auto& c = in.contacts[i];
    const Eigen::Vector3d& f = r.force_N[i];
    F += f;
    M += c.point_m.cross(f);
    const double a = c.normal.dot(f);
    EXPECT_GE(a, -1e-9 * in.force_N.norm());
    EXPECT_LE((f - a * c.normal).norm(), (*r.rho + 1e-7) * c.mu_s * a + 1e-9 * in.force_N.norm());
  }
  EXPECT_LT(F.norm(), 1e-8 * in.force_N.norm()) << [&] {
    std::string d = "rho " + std::to_string(*r.rho) + " steps " + std::to_string(r.newton_steps) + "\n";
    for (size_t i = 0; i < in.contacts.size(); ++i) {
      char b[300];
      std::snprintf(b, sizeof b, "p %.3f %.3f %.3f n %.4f %.4f %.4f mu %.3f f %.6g %.6g %.6g\n", in.contacts[i].point_m.x(),
                    in.contacts[i].point_m.y(), in.contacts[i].point_m.z(), in.contacts[i].normal.x(), in.contacts[i].normal.y(),
                    in.contacts[i].normal.z(), in.contacts[i].mu_s, r.force_N[i].x(), r.force_N[i].y(), r.force_N[i].z());
      d += b;
    }
    return d;
  }();
  EXPECT_LT(M.norm(), 1e-8 * in.force_N.norm());
}

TEST(ContactMargin, OnePlaneIsTheClosedFormAndThePapersIndex) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const Attitude a{Deg(25.0 * u(rng)), Deg(25.0 * u(rng))};
    const double mu = 0.3 + 0.7 * u01(rng);
    RobotContactState st = OnOnePlane(a, mu);
    st.arm.theta1_rad = Deg(180.0 * u(rng));
    const ContactMarginInput in = RobotContacts(st);
    const ContactMarginResult r = EvaluateContactMargin(in);
    ExpectBalanced(in, r);
    const Eigen::Vector3d n = testing::RotationAA(a) * Eigen::Vector3d::UnitZ();
    const double tan_theta = std::sqrt(1.0 - n.z() * n.z()) / n.z();
    EXPECT_NEAR(*r.rho, tan_theta / mu, 1e-7);
    // The paper's index on the same plane (all four wheels on S1 = S2).
    SlipInput p;
    p.contact_case = ContactCase::kFront;
    p.robot_attitude = a;
    p.surfaces = {Surface{a, mu}, Surface{a, mu}};
    p.arm = st.arm;
    const SlipResult paper = EvaluateSlip(p);
    if (paper.ok()) {
      EXPECT_NEAR(*r.margin, *paper.Isg, 1e-7) << testing::Replay(p);
    }
  }
}

// Three wheels on one plane: the weight's line of action must meet the plane inside the support
// triangle (then ρ* = tan θ/μs, every wheel's force parallel to the weight), else no equilibrium.
TEST(ContactMargin, ThreeWheelsNeedTheWeightOverTheirTriangle) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0, outside = 0;
  for (int i = 0; i < 400; ++i) {
    const Attitude a{Deg(20.0 * u(rng)), Deg(20.0 * u(rng))};
    RobotContactState st = OnOnePlane(a, 0.8);
    st.wheel_surface[i % 4].reset();
    st.arm.theta1_rad = Deg(180.0 * u(rng));
    st.robot.cog.kr_m = 0.15 * std::abs(u(rng));  // move the CoG around, sometimes off the triangle
    st.robot.cog.kd_m = 0.1 + 0.4 * std::abs(u(rng));
    const ContactMarginInput in = RobotContacts(st);
    ASSERT_EQ(in.contacts.size(), 3u);
    // Independent: where the gravity line through the CoG meets the contact plane z = 0 (C frame).
    const CogConstants& k = st.robot.cog;
    const double t1 = st.arm.theta1_rad;
    const Eigen::Vector3d cog(k.ka_m + k.kr_m * std::cos(t1), k.kb_m + k.kr_m * std::sin(t1),
                              k.kc * st.robot.arm_d2c_m + k.kd_m);  // eq 4, d2 = d2c
    const Eigen::Vector3d g = testing::RotationAA(a).transpose() * -Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d foot = cog - (cog.z() / g.z()) * g;
    auto side = [&](int i0, int i1) {
      const Eigen::Vector3d e = in.contacts[i1].point_m - in.contacts[i0].point_m, q = foot - in.contacts[i0].point_m;
      return e.x() * q.y() - e.y() * q.x();
    };
    const double s0 = side(0, 1), s1 = side(1, 2), s2 = side(2, 0);
    const double margin = std::min({std::abs(s0), std::abs(s1), std::abs(s2)});
    if (margin < 1e-4) continue;  // on an edge: either verdict is right
    const bool in_triangle = (s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0);
    const ContactMarginResult r = EvaluateContactMargin(in);
    if (in_triangle) {
      ++inside;
      ExpectBalanced(in, r);
      const Eigen::Vector3d n = in.contacts[0].normal;
      const double tan_theta = n.cross(-g).norm() / n.dot(-g);
      EXPECT_NEAR(*r.rho, tan_theta / 0.8, 1e-7);
    } else {
      ++outside;
      EXPECT_EQ(r.status, ContactMarginStatus::kNoEquilibrium) << "rho " << r.rho.value_or(-1);
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 20);
}

// Four wheels on two surfaces: the mechanics model solves a relaxation (the pairs' resultants in
// their cones) and its wheel-by-wheel forces are one admissible set: ρ_pairs ≤ ρ* ≤ max wheel
// fraction of that set. On the pure-pitch front crossings (left and right wheels mirror images)
// both bounds meet, and the paper's rules, where they give the same state, give the same ρ.
TEST(ContactMargin, BetweenTheMechanicsModelsBoundsAndEqualOnPlanarCases) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  int compared = 0, planar = 0, paper_same = 0;
  for (int i = 0; i < 1200; ++i) {
    const bool plan = i % 3 == 0;
    SlipInput in = testing::PlausibleRandom(rng, static_cast<ContactCase>(i % 4), true, true);
    if (plan) {
      in.contact_case = ContactCase::kFront;
      in.robot_attitude = {0.0, Deg(15.0 * u(rng))};
      for (auto& s : in.surfaces) s.attitude = {0.0, Deg(15.0 * u(rng))};
      in.arm.theta1_rad = u01(rng) < 0.5 ? 0.0 : kPi;
      in.robot.cog.kb_m = 0.0;
    }
    in.options.delta_model = DeltaModel::kMechanics;
    const SlipResult m = EvaluateSlip(in);
    if (!m.ok()) continue;
    const ContactMarginInput ci = RobotContacts(ContactStateOf(in));
    const ContactMarginResult r = EvaluateContactMargin(ci);
    ExpectBalanced(ci, r);
    const auto& md = *m.four_wheel->mechanics;
    const double upper = *std::max_element(md.wheel_fraction.begin(), md.wheel_fraction.end());
    EXPECT_GE(*r.rho, md.rho - 1e-7) << testing::Replay(in);
    EXPECT_LE(*r.rho, upper + 1e-7) << testing::Replay(in);
    ++compared;
    if (!plan) continue;
    ++planar;
    EXPECT_NEAR(*r.rho, md.rho, 1e-7) << testing::Replay(in);
    in.options.delta_model = DeltaModel::kRules;
    const SlipResult p = EvaluateSlip(in);
    if (p.ok() && std::abs(*p.mu2 - *m.mu2) < 1e-9) {
      ++paper_same;
      EXPECT_NEAR(*r.rho, std::max(*p.mu1 / in.surfaces[0].mu_s, *p.mu2 / in.surfaces[1].mu_s), 1e-7);
    }
  }
  std::printf("compared %d, planar %d, paper's state on %d\n", compared, planar, paper_same);
  EXPECT_GT(compared, 800);
  EXPECT_GT(planar, 300);
  EXPECT_GT(paper_same, 100);
}

// Two wheels and the end effector in the symmetry plane (the paper's Fig. 13 runs): the normal
// forces are fixed by statics (N^lim = N), so the paper's Is is 1 − μ/μs and the margin equals it.
TEST(ContactMargin, TwoWheelsAndTheEndEffectorAreThePapersIndex) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  int compared = 0;
  for (int i = 0; i < 300; ++i) {
    SlipInput in;
    in.contact_case = ContactCase::kTwoWheel;
    in.two_wheel = {SupportPair::kRear, 1};
    in.ee.surface = 2;
    in.robot_attitude = {0.0, Deg(20.0 * u(rng))};
    in.surfaces[0] = {{0.0, Deg(20.0 * u(rng))}, 0.3 + 0.7 * u01(rng)};
    in.surfaces[1] = {{0.0, Deg(20.0 * u(rng))}, 0.5};
    in.robot.cog.kb_m = 0.0;
    in.arm = {0.0, in.robot.arm_d2c_m};
    const SlipResult p = EvaluateSlip(in);
    if (!p.ok()) continue;
    const ContactMarginInput ci = RobotContacts(ContactStateOf(in));
    ASSERT_EQ(ci.contacts.size(), 3u);
    const ContactMarginResult r = EvaluateContactMargin(ci);
    ExpectBalanced(ci, r);
    EXPECT_NEAR(*r.rho, *p.mu1 / in.surfaces[0].mu_s, 1e-7) << testing::Replay(in);
    EXPECT_NEAR(r.force_N[2].norm(), *p.F5_N, 1e-6 * in.robot.weight_N) << testing::Replay(in);
    ++compared;
  }
  EXPECT_GT(compared, 200);
}

// Contact sets the paper has no case for: a diagonal split, three surfaces, three wheels on two.
// A random robot contact state: tilted surfaces of random μs under the wheels, a wheel lifted every
// `lift_period` states, sometimes a pressing end effector, a random arm angle.
RobotContactState RandomState(std::mt19937_64& rng, int i, int lift_period = 3) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  RobotContactState st;
  st.robot_attitude = {Deg(15.0 * u(rng)), Deg(15.0 * u(rng))};
  std::array<Surface, 3> s;
  for (auto& x : s) x = {{st.robot_attitude.roll_rad + Deg(12.0 * u(rng)), st.robot_attitude.pitch_rad + Deg(12.0 * u(rng))}, 0.4 + 0.6 * u01(rng)};
  for (int w = 0; w < 4; ++w) st.wheel_surface[w] = s[(w + i) % 3];
  if (i % lift_period == 1) st.wheel_surface[i % 4].reset();
  if (i % 5 == 2) {
    st.ee = RobotContactState::EndEffector::kPressing;
    st.ee_force_N = 40.0 * u01(rng);
    st.ee_surface = s[0];
  }
  st.arm.theta1_rad = Deg(180.0 * u(rng));
  return st;
}

TEST(ContactMargin, AnyContactSetIsBalancedAndMirrorSymmetric) {
  std::mt19937_64 rng(13);
  int ok = 0;
  for (int i = 0; i < 400; ++i) {
    const RobotContactState st = RandomState(rng, i, 4);
    const ContactMarginInput in = RobotContacts(st);
    const ContactMarginResult r = EvaluateContactMargin(in);
    if (!r.ok()) {
      EXPECT_EQ(r.status, ContactMarginStatus::kNoEquilibrium);
      continue;
    }
    ++ok;
    ExpectBalanced(in, r);
    // The mirror image y → −y: the same ρ*.
    RobotContactState mirror = st;
    mirror.robot_attitude.roll_rad = -st.robot_attitude.roll_rad;
    mirror.arm.theta1_rad = -st.arm.theta1_rad;
    const int swap[4] = {1, 0, 3, 2};
    for (int w = 0; w < 4; ++w) {
      mirror.wheel_surface[w] = st.wheel_surface[swap[w]];
      if (mirror.wheel_surface[w]) mirror.wheel_surface[w]->attitude.roll_rad *= -1.0;
    }
    mirror.ee_surface.attitude.roll_rad *= -1.0;
    const ContactMarginResult rm = EvaluateContactMargin(RobotContacts(mirror));
    ASSERT_TRUE(rm.ok()) << rm.message;
    EXPECT_NEAR(*rm.rho, *r.rho, 1e-7);
  }
  EXPECT_GT(ok, 300);
}

// On one plane with one μs and the weight alone, ρ* is the single-plane closed form tan θ / μs
// (slip-model.md I4; cos θ = cos φ cos α for a plane rolled by φ and pitched by α), on three wheels
// or four and in any arm pose: G2b gives it without an iteration, and the interior-point iteration
// agrees. A pressing end effector adds a couple, and the general solver answers, as the iteration.
TEST(ContactMargin, OnOnePlaneTheWeightAloneNeedsTanThetaOverMu) {
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  ContactMarginOptions reference;
  reference.polish = false;
  int closed = 0, pressing = 0;
  for (int i = 0; i < 300; ++i) {
    RobotContactState st;
    st.robot_attitude = {Deg(25.0 * u(rng)), Deg(25.0 * u(rng))};
    const Surface plane{st.robot_attitude, 0.4 + 0.6 * u01(rng)};
    for (auto& w : st.wheel_surface) w = plane;
    if (i % 3 == 1) st.wheel_surface[i % 4].reset();
    st.arm.theta1_rad = Deg(180.0 * u(rng));
    const bool press = i % 4 == 3;
    if (press) {
      st.ee = RobotContactState::EndEffector::kPressing;
      st.ee_force_N = 10.0 + 30.0 * u01(rng);
      st.ee_surface = plane;
    }
    const ContactMarginInput in = RobotContacts(st);
    const ContactMarginResult fast = EvaluateContactMargin(in), ipm = EvaluateContactMargin(in, reference);
    ASSERT_EQ(fast.status, ipm.status) << "case " << i << ": " << fast.message << " / " << ipm.message;
    if (!fast.ok()) continue;
    ExpectBalanced(in, fast);
    EXPECT_NEAR(*fast.rho, *ipm.rho, 1e-8 * std::max(1.0, *ipm.rho)) << "case " << i;
    if (press) {
      pressing += !fast.single_plane;
      continue;
    }
    ++closed;
    const double theta = std::acos(std::cos(st.robot_attitude.roll_rad) * std::cos(st.robot_attitude.pitch_rad));
    EXPECT_TRUE(fast.single_plane) << "case " << i;
    EXPECT_EQ(fast.newton_steps, 0);
    EXPECT_NEAR(*fast.rho, std::tan(theta) / plane.mu_s, 1e-12) << "case " << i;
  }
  EXPECT_GT(closed, 150);
  EXPECT_GT(pressing, 50);
}

// With rho_limit = 1 (all a caller needs of a rest that cannot hold), a state whose ρ* exceeds it
// ends with that certified, and every other state gives the same ρ* as without the limit.
TEST(ContactMargin, ALimitCertifiesTheStatesBeyondIt) {
  std::mt19937_64 rng(41);
  ContactMarginOptions limited;
  limited.rho_limit = 1.0;
  int beyond = 0, within = 0;
  for (int i = 0; i < 600; ++i) {
    RobotContactState st = RandomState(rng, i);
    st.robot_attitude.roll_rad *= 2.5;  // steeper, so that some states need more than the cones
    for (auto& w : st.wheel_surface)
      if (w) w->attitude.roll_rad *= 2.5;
    const ContactMarginInput in = RobotContacts(st);
    const ContactMarginResult exact = EvaluateContactMargin(in), r = EvaluateContactMargin(in, limited);
    ASSERT_EQ(r.status, exact.status) << "case " << i;
    if (!exact.ok()) continue;
    if (*exact.rho > 1.0 + 1e-9) {
      ++beyond;
      EXPECT_TRUE(r.beyond_limit) << "case " << i;
      EXPECT_EQ(*r.margin, 0.0);
      if (r.limit_only) EXPECT_EQ(*r.rho, 1.0);
      else EXPECT_NEAR(*r.rho, *exact.rho, 1e-8 * *exact.rho) << "case " << i;
    } else if (*exact.rho < 1.0 - 1e-9) {
      ++within;
      EXPECT_FALSE(r.limit_only) << "case " << i;
      EXPECT_NEAR(*r.rho, *exact.rho, 1e-8) << "case " << i;
    }
  }
  EXPECT_GT(beyond, 20);
  EXPECT_GT(within, 200);
}

// Fewer contacts never need less friction: a triple's optimal forces, with none on the fourth
// wheel, balance the same load on four (what lets traversability skip the four wheels' rest once
// a triple on the same plane holds).
TEST(ContactMargin, ThreeWheelsOfFourNeverNeedLessFriction) {
  std::mt19937_64 rng(43);
  int compared = 0;
  for (int i = 0; i < 300; ++i) {
    RobotContactState four = RandomState(rng, 3 * i);  // i·3 % 3 == 0: no wheel lifted
    const ContactMarginResult all = EvaluateContactMargin(RobotContacts(four));
    for (int lifted = 0; lifted < 4; ++lifted) {
      RobotContactState three = four;
      three.wheel_surface[lifted].reset();
      const ContactMarginResult some = EvaluateContactMargin(RobotContacts(three));
      if (!some.ok()) continue;
      ASSERT_TRUE(all.ok()) << "case " << i;
      EXPECT_LE(*all.rho, *some.rho + 1e-9) << "case " << i << " lifted " << lifted;
      ++compared;
    }
  }
  EXPECT_GT(compared, 300);
}

// The KKT polish (G4) against the interior-point iteration alone, on three and four wheels: the
// same verdict and ρ*, and the polish ends most solves.
TEST(ContactMargin, ThePolishGivesTheInteriorPointAnswer) {
  std::mt19937_64 rng(29);
  ContactMarginOptions reference;
  reference.polish = false;
  int ok = 0, polished = 0;
  long fast_steps = 0, ipm_steps = 0;
  for (int i = 0; i < 400; ++i) {
    const ContactMarginInput in = RobotContacts(RandomState(rng, i));
    const ContactMarginResult fast = EvaluateContactMargin(in);
    const ContactMarginResult ipm = EvaluateContactMargin(in, reference);
    ASSERT_EQ(fast.status, ipm.status) << "case " << i << ": " << fast.message << " / " << ipm.message;
    EXPECT_FALSE(ipm.polished);
    if (!fast.ok()) continue;
    ++ok;
    polished += fast.polished;
    ExpectBalanced(in, fast);
    EXPECT_NEAR(*fast.rho, *ipm.rho, 1e-8 * std::max(1.0, *ipm.rho)) << "case " << i;
    fast_steps += fast.newton_steps;
    ipm_steps += ipm.newton_steps;
  }
  EXPECT_GT(ok, 300);
  EXPECT_GT(polished, ok * 8 / 10);
  EXPECT_LT(fast_steps, ipm_steps * 7 / 10);
}

// Along a motion (1 cm and 1° a step, the chassis rolling over a surface's edge) and over a
// costmap cell's headings, each state started from the previous one's optimum gives the cold
// answer, in most states without any interior-point solve.
TEST(ContactMargin, AWarmStartFromTheNeighbouringStateGivesTheColdAnswer) {
  std::mt19937_64 rng(31);
  int states = 0, by_polish_alone = 0;
  for (int run = 0; run < 24; ++run) {
    const RobotContactState st0 = RandomState(rng, run);
    ContactMarginResult prev;
    for (int step = 0; step < 40; ++step) {
      RobotContactState st = st0;
      // heading turns the surfaces' attitudes in the robot frame; the chassis rolls and pitches
      const double turn = Deg(1.0 * step);
      st.robot_attitude.pitch_rad += 0.3 * turn;
      for (auto& w : st.wheel_surface)
        if (w) w->attitude = {w->attitude.roll_rad * std::cos(turn) + w->attitude.pitch_rad * std::sin(turn),
                              w->attitude.pitch_rad * std::cos(turn) - w->attitude.roll_rad * std::sin(turn)};
      const ContactMarginInput in = RobotContacts(st);
      const ContactMarginResult cold = EvaluateContactMargin(in);
      const ContactMarginResult warm = EvaluateContactMargin(in, {}, step > 0 ? &prev : nullptr);
      ASSERT_EQ(warm.status, cold.status) << "run " << run << " step " << step;
      prev = warm;
      if (!cold.ok()) continue;
      ExpectBalanced(in, warm);
      EXPECT_NEAR(*warm.rho, *cold.rho, 1e-8 * std::max(1.0, *cold.rho)) << "run " << run << " step " << step;
      if (step == 0) continue;
      ++states;
      by_polish_alone += warm.polished && warm.outer_steps == 0;
    }
  }
  EXPECT_GT(states, 500);
  EXPECT_GT(by_polish_alone, states * 3 / 4);
}

TEST(ContactMargin, BadInputIsNamedAndNeverNaN) {
  ContactMarginInput in;
  EXPECT_EQ(EvaluateContactMargin(in).status, ContactMarginStatus::kInvalidInput);
  in.contacts.push_back({{0, 0, 0}, {0, 0, 1}, 0.5, 0});
  in.force_N = {0, 0, -100};
  in.contacts[0].normal = {0, 0, 2};
  auto r = EvaluateContactMargin(in);
  EXPECT_EQ(r.status, ContactMarginStatus::kInvalidInput);
  EXPECT_NE(r.message.find("contact 0"), std::string::npos) << r.message;
  in.contacts[0].normal = {0, 0, 1};
  in.contacts[0].mu_s = std::nan("");
  EXPECT_EQ(EvaluateContactMargin(in).status, ContactMarginStatus::kInvalidInput);
  in.contacts[0].mu_s = 0.5;
  in.force_N.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(EvaluateContactMargin(in).status, ContactMarginStatus::kInvalidInput);
  // One contact under the load: balanced by a pure normal force.
  in.force_N = {0, 0, -100};
  r = EvaluateContactMargin(in);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(*r.rho, 0.0, 1e-8);
  EXPECT_NEAR(r.force_N[0].z(), 100.0, 1e-6);
  // The same contact beside the load's line: a moment nothing balances.
  in.moment_Nm = {5, 0, 0};
  EXPECT_EQ(EvaluateContactMargin(in).status, ContactMarginStatus::kNoEquilibrium);
  // A load that pulls the robot off its contact.
  in.moment_Nm.setZero();
  in.force_N = {0, 0, 100};
  EXPECT_EQ(EvaluateContactMargin(in).status, ContactMarginStatus::kNoEquilibrium);
  // Sideways on a level contact: needs 1/0.5 = 2 cones, beyond the limit, margin 0.
  in.force_N = {50, 0, -50};
  r = EvaluateContactMargin(in);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(*r.rho, 2.0, 1e-7);
  EXPECT_TRUE(r.beyond_limit);
  EXPECT_EQ(*r.margin, 0.0);
}

}  // namespace
}  // namespace slipnav::slip
