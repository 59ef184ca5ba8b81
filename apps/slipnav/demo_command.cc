// `slipnav demo` (and `slipnav` without arguments): the default job on embedded scenes.
//  1. The obstacles A, B, C of the paper's Tab. 4 (slip-model.md §12.3), with robot attitudes chosen here
//     (the paper does not give them) and printed with every row.
//  2. A roll sweep of the robot standing on one surface, showing Isg fall to 0 at atan(μs).

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "slipnav/slip/io/robot_yaml.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::app {
namespace {

using namespace slipnav::slip;

constexpr double kUnsafeBelow = 0.2;  // the paper's recommended threshold (slip-model.md §12.2)

std::string Fmt(const std::optional<double>& x, const char* f = "%.3f") {
  if (!x) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, *x);
  return b;
}

std::string Verdict(const SlipResult& r) {
  if (!r.ok()) return "UNSAFE (model cannot evaluate: " + std::string(ToString(r.status)) + ")";
  return r.SafeIsg() >= kUnsafeBelow ? "safe" : "UNSAFE (Isg < 0.2)";
}

struct Row {
  std::string label;
  SlipInput input;
  std::string attitude_note;
};

void PrintHeader() {
  std::printf("  %-44s %-9s %15s %6s  %-16s %5s %5s %5s %5s %5s  %s\n", "obstacle / stage", "case",
              "robot roll,pitch", "F5 N", "delta rule", "mu1", "mu2", "Is1", "Is2", "Isg", "verdict");
}

void PrintRow(const Row& row) {
  const SlipResult r = EvaluateSlip(row.input);
  const SlipInput& in = row.input;
  char attitude[32];
  std::snprintf(attitude, sizeof attitude, "%6.2f,%6.2f", RadToDeg(in.robot_attitude.roll_rad),
                RadToDeg(in.robot_attitude.pitch_rad));
  std::printf("  %-44s %-9s %15s %6.1f  %-16s %5s %5s %5s %5s %5s  %s\n", row.label.c_str(),
              std::string(ToString(in.contact_case)).c_str(), attitude, r.F5_N.value_or(0.0),
              r.delta_rule ? std::string(ToString(*r.delta_rule)).c_str() : "-", Fmt(r.mu1, "%.3f").c_str(),
              Fmt(r.mu2, "%.3f").c_str(), Fmt(r.Is1, "%.3f").c_str(), Fmt(r.Is2, "%.3f").c_str(),
              Fmt(r.Isg, "%.3f").c_str(), Verdict(r).c_str());
}

Surface Deg(double pitch_deg, double roll_deg, double mu) {
  return Surface{Attitude{DegToRad(roll_deg), DegToRad(pitch_deg)}, mu};
}

// The rows of part 1: Tab. 4 obstacles (surfaces from the paper; robot attitudes chosen here).
std::vector<Row> Tab4Rows(const RobotModel& robot) {
  auto make = [&](ContactCase cc, Surface s1, Surface s2, double roll_deg, double pitch_deg) {
    SlipInput in;
    in.contact_case = cc;
    in.robot = robot;
    in.surfaces = {s1, s2};
    in.robot_attitude = {DegToRad(roll_deg), DegToRad(pitch_deg)};
    return in;
  };
  std::vector<Row> rows;
  {
    const Surface s1 = Deg(-5.00, 0.00, 1.0), s2 = Deg(9.67, -2.58, 0.2);
    rows.push_back({"A frontal ascent: front pair on S2", make(ContactCase::kFront, s1, s2, -1.29, 2.335),
                    "robot attitude: mean of S1 and S2 roll and pitch"});
    SlipInput deployed = make(ContactCase::kFront, s1, s2, -1.29, 2.335);
    deployed.arm.d2_m = robot.arm_d2c_m - 0.060;  // second link lowered 60 mm
    deployed.ee = {30.0, 1};
    rows.push_back({"A  the same, arm lowered pressing 30 N on S1", deployed,
                    "same attitude; d2 = d2c - 60 mm, measured F5 = 30 N normal to S1"});
    SlipInput on_s2 = MakeSingleSurfaceInput(s2, robot);
    rows.push_back({"A  after the crossing: four wheels on S2", on_s2, "robot parallel to S2 (mu_s = 0.2)"});
  }
  {
    const Surface s1 = Deg(7.7, 0.00, 0.4), s2 = Deg(7.50, -4.33, 0.4);
    rows.push_back({"B lateral descent: right pair on S2", make(ContactCase::kRight, s1, s2, -2.165, 7.6),
                    "robot attitude: mean of S1 and S2 roll and pitch"});
    SlipInput two = make(ContactCase::kTwoWheel, s1, s2, -5.0, 7.7);
    two.two_wheel = {SupportPair::kLeft, 1};
    two.arm.theta1_rad = DegToRad(-90.0);
    two.ee.surface = 2;
    rows.push_back({"B stage C: left pair on S1, arm on S2", two,
                    "right side lifted 5 deg above S1; arm pointing right (theta1 = -90 deg), F5 computed"});
  }
  {
    const Surface s1 = Deg(0.0, 10.0, 0.4), s2 = Deg(0.0, 10.0, 0.4);
    rows.push_back({"C lateral trench: right pair on S2", make(ContactCase::kRight, s1, s2, 14.0, 0.0),
                    "parallel planes with a step: robot rolled 4 deg more than the planes"});
    SlipInput two = make(ContactCase::kTwoWheel, s1, s2, 5.0, 0.0);
    two.two_wheel = {SupportPair::kLeft, 1};
    two.arm.theta1_rad = DegToRad(-90.0);
    two.ee.surface = 2;
    rows.push_back({"C like B: left pair on S1, arm on S2", two,
                    "right side lifted 5 deg above S1; arm pointing right, F5 computed"});
  }
  return rows;
}

}  // namespace

int RunDemo(const DemoOptions& opt) {
  RobotModel robot = LazaroRobot();
  if (!opt.robot_path.empty()) {
    try {
      robot = slip::io::LoadRobotYaml(opt.robot_path);
    } catch (const std::exception& e) {
      std::cerr << "slipnav demo: " << e.what() << "\n";
      return kExitUsage;
    }
  }
  std::printf("slipnav demo — slip index Is of Garcia & Duarte (2025); robot '%s' (W = %.1f N)%s\n",
              robot.name.c_str(), robot.weight_N,
              robot.placeholders ? ", with placeholder r_w and CoG constants (docs/slip-model.md §3.1)" : "");
  std::printf("Isg = min(Is1, Is2): 1 = full grip, 0 = imminent total slip; below %.1f is unsafe.\n\n",
              kUnsafeBelow);

  const std::vector<Row> rows = Tab4Rows(robot);
  std::printf("1. Obstacles of the paper's Tab. 4 (surface angles and mu_s from the paper):\n");
  std::printf("   A: S1 pitch -5.00 roll 0.00 mu 1.0 | S2 pitch 9.67 roll -2.58 mu 0.2\n");
  std::printf("   B: S1 pitch  7.70 roll 0.00 mu 0.4 | S2 pitch 7.50 roll -4.33 mu 0.4\n");
  std::printf("   C: S1 pitch  0.00 roll 10.0 mu 0.4 | S2 pitch 0.00 roll 10.00 mu 0.4\n");
  PrintHeader();
  for (const Row& row : rows) PrintRow(row);
  std::printf("  Robot attitudes and arm states are chosen here (the paper does not give them):\n");
  for (const Row& row : rows) std::printf("    %-44s %s\n", row.label.c_str(), row.attitude_note.c_str());

  // ---- 2. Roll sweep on one surface --------------------------------------------------------------
  const double mu_s = 0.522;  // the paper's measured friction (slip-model.md §12.1)
  std::printf("\n2. Roll sweep: all four wheels on one surface, mu_s = %.3f, pitch 0, robot parallel to it\n",
              mu_s);
  std::printf("   %8s  %8s  %8s  %s\n", "roll_deg", "mu", "Isg", "");
  auto eval_roll = [&](double roll_rad) {
    return EvaluateSlip(MakeSingleSurfaceInput(Surface{Attitude{roll_rad, 0.0}, mu_s}, robot));
  };
  for (double roll_deg = 0.0; roll_deg <= 35.0 + 1e-9; roll_deg += 2.5) {
    const SlipResult r = eval_roll(DegToRad(roll_deg));
    std::printf("   %8.2f  %8s  %8s  %s\n", roll_deg, Fmt(r.mu1).c_str(), Fmt(r.Isg).c_str(),
                r.beyond_limit ? "beyond the friction limit: slides" : Verdict(r).c_str());
  }
  // Where does Isg reach 0? Bisection on the model itself, compared with atan(mu_s).
  double lo = 0.0, hi = DegToRad(60.0);
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (eval_roll(mid).SafeIsg() > 0.0 ? lo : hi) = mid;
  }
  std::printf("   Isg reaches 0 at roll %.4f deg; atan(mu_s) = %.4f deg (paper: 27.56 deg)\n", RadToDeg(hi),
              RadToDeg(std::atan(mu_s)));
  return kExitOk;
}

Command AddDemo(CLI::App& app) {
  auto opt = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Score the paper's Tab. 4 obstacles A, B, C and a roll sweep on one surface (the default job)");
  cmd->add_option("--robot", opt->robot_path, "robot description (YAML, SI units)")->check(CLI::ExistingFile);
  return {cmd, [opt] { return RunDemo(*opt); }};
}

}  // namespace slipnav::app
