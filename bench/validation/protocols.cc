// Experiment definitions. The engine is never tuned toward the model: the settings are the solver
// settings of sim.cc for every run, and the geometry follows the paper's description.

#include "protocols.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include <Eigen/Geometry>

namespace slipnav::validation {
namespace {

using slip::ContactCase;
using slip::DegToRad;

constexpr double kMu = 0.522;  // the paper's measured friction (slip-model.md §12.1)
constexpr double kMaxTurnDeg = 60.0;

SimExperiment Base(const std::string& name) {
  SimExperiment e;
  e.name = name;
  e.robot = slip::LazaroRobot();
  e.arm = {0.0, e.robot.arm_d2c_m};  // end effector in the contact plane
  e.duration_s = kMaxTurnDeg / kRateDegPerS;
  return e;
}

SimSurface Plane(Eigen::Vector2d xr, Eigen::Vector2d yr, Eigen::Vector3d axis = Eigen::Vector3d::UnitY(),
                 double rate_deg_s = 0.0, slip::Attitude initial = {}) {
  SimSurface s;
  s.initial = initial;
  s.axis_W = axis;
  s.rate_rad_s = DegToRad(rate_deg_s);
  s.x_range = xr;
  s.y_range = yr;
  s.mu_s = kMu;
  return s;
}

Eigen::Vector3d Yawed(const Eigen::Vector3d& axis, double deg) {
  return Eigen::AngleAxisd(DegToRad(deg), Eigen::Vector3d::UnitZ()) * axis;
}

}  // namespace

std::vector<Protocol> FourWheelProtocols() {
  struct Shape {
    const char* id;
    const char* description;
    bool front;               // front pair on S2 (else the right pair)
    Eigen::Vector3d axis;     // hinge axis of S2
    double sense;             // +1 / −1: direction of rotation
  };
  const Shape shapes[] = {
      {"a", "front pair on S2, S2 pitching down", true, Eigen::Vector3d::UnitY(), +1},
      {"b", "front pair on S2, S2 pitching up", true, Eigen::Vector3d::UnitY(), -1},
      {"c", "right pair on S2, S2 rolling down", false, Eigen::Vector3d::UnitX(), +1},
      {"d", "right pair on S2, S2 rolling up", false, Eigen::Vector3d::UnitX(), -1},
      {"e", "front pair on S2, S2 turning in two directions (hinge 30 deg off Yw)", true,
       Yawed(Eigen::Vector3d::UnitY(), 30.0), +1},
      {"f", "right pair on S2, S2 turning in two directions (hinge 30 deg off Xw)", false,
       Yawed(Eigen::Vector3d::UnitX(), 30.0), +1},
  };
  std::vector<Protocol> out;
  for (const Shape& sh : shapes) {
    for (double f5 : {0.0, 15.0, 30.0, 45.0}) {
      Protocol p;
      p.id = std::string(sh.id) + "-F" + std::to_string(static_cast<int>(f5));
      p.description = sh.description;
      SimExperiment e = Base(p.id);
      if (sh.front) {
        e.surfaces = {Plane({-1.5, 0.0}, {-1.0, 1.0}), Plane({0.0, 1.5}, {-1.0, 1.0}, sh.axis, sh.sense * kRateDegPerS)};
        e.wheel_surface = {1, 1, 0, 0};
        p.contact_case = ContactCase::kFront;
        e.arm.theta1_rad = 0.0;  // end effector ahead, over S2
      } else {
        e.surfaces = {Plane({-1.5, 1.5}, {0.0, 1.2}), Plane({-1.5, 1.5}, {-1.2, 0.0}, sh.axis, sh.sense * kRateDegPerS)};
        e.wheel_surface = {0, 1, 0, 1};
        p.contact_case = ContactCase::kRight;
        e.arm.theta1_rad = DegToRad(-30.0);  // end effector ahead and to the right, over S2
      }
      e.ee_force_N = f5;
      e.ee_surface = 2;
      p.experiment = e;
      out.push_back(p);
    }
  }
  return out;
}

std::vector<Protocol> TwoWheelProtocols() {
  std::vector<Protocol> out;
  auto make = [&](const std::string& id, const std::string& desc, bool rear_support, Eigen::Vector3d axis,
                  double sense, bool both_turn) {
    Protocol p;
    p.id = id;
    p.description = desc;
    SimExperiment e = Base(id);
    e.ee_contact = true;
    e.ee_surface = 2;
    p.contact_case = ContactCase::kTwoWheel;
    if (rear_support) {  // front pair lifted, end effector ahead on S2
      e.surfaces = {Plane({-1.5, 0.0}, {-1.0, 1.0}, axis, sense * kRateDegPerS),
                    Plane({0.0, 1.5}, {-1.0, 1.0}, axis, both_turn ? sense * kRateDegPerS : 0.0)};
      e.wheel_present = {false, false, true, true};
      e.arm.theta1_rad = 0.0;
      p.two_wheel = {slip::SupportPair::kRear, 1};
    } else {  // right pair lifted, end effector to the right on S2
      e.surfaces = {Plane({-1.5, 1.5}, {0.0, 1.2}, axis, sense * kRateDegPerS),
                    Plane({-1.5, 1.5}, {-1.2, 0.0}, axis, both_turn ? sense * kRateDegPerS : 0.0)};
      e.wheel_present = {true, false, true, false};
      e.arm.theta1_rad = DegToRad(-90.0);
      p.two_wheel = {slip::SupportPair::kLeft, 1};
    }
    p.experiment = e;
    out.push_back(p);
  };
  make("tw-rear-roll", "rear pair on S1 + end effector on S2; S1 rolling", true, Eigen::Vector3d::UnitX(), +1, false);
  make("tw-rear-pitch", "rear pair on S1 + end effector on S2; S1 pitching", true, Eigen::Vector3d::UnitY(), -1, false);
  make("tw-rear-both", "rear pair + end effector; S1 and S2 rolling together", true, Eigen::Vector3d::UnitX(), +1, true);
  make("tw-left-pitch", "left pair on S1 + end effector on S2; S1 pitching", false, Eigen::Vector3d::UnitY(), +1, false);
  make("tw-left-roll", "left pair on S1 + end effector on S2; S1 rolling", false, Eigen::Vector3d::UnitX(), -1, false);
  make("tw-left-both", "left pair + end effector; S1 and S2 pitching together", false, Eigen::Vector3d::UnitY(), +1, true);
  return out;
}

std::vector<Protocol> PlatformProtocols() {
  std::vector<Protocol> out;
  auto make = [&](const std::string& id, const std::string& desc, double s1_roll_deg, double sense) {
    Protocol p;
    p.id = id;
    p.description = desc;
    SimExperiment e = Base(id);
    const slip::Attitude start{DegToRad(s1_roll_deg), 0.0};
    e.surfaces = {Plane({-1.5, 1.5}, {0.0, 1.2}, Eigen::Vector3d::UnitX(), 0.0, start),
                  Plane({-1.5, 1.5}, {-1.2, 0.0}, Eigen::Vector3d::UnitX(), sense * kRateDegPerS, start)};
    e.wheel_surface = {0, 1, 0, 1};
    p.contact_case = ContactCase::kRight;  // left wheels on S1, right wheels on S2 (slip-model.md §12.7)
    p.experiment = e;
    out.push_back(p);
  };
  make("fig18-level-down", "Fig. 18: S1 level, S2 rolling (right side down)", 0.0, +1);
  make("fig18-level-up", "Fig. 18: S1 level, S2 rolling (right side up)", 0.0, -1);
  make("fig18-s1roll-up", "Fig. 18: S1 at roll -18 deg, S2 rolling from there (right side up)", -18.0, -1);
  return out;
}

std::vector<Protocol> CompoundProtocols() {
  std::vector<Protocol> out;
  // The whole scene tilted first (both planes at `tilt`), then S2 turned about the hinge line
  // between them — which lies in both tilted planes — or about an oblique hinge.
  auto make = [&](const std::string& id, const std::string& desc, bool front, slip::Attitude tilt, Eigen::Vector3d axis,
                  double sense, double f5) {
    Protocol p;
    p.id = id;
    p.description = desc;
    SimExperiment e = Base(id);
    if (front) {
      e.surfaces = {Plane({-1.5, 0.0}, {-1.0, 1.0}, axis, 0.0, tilt), Plane({0.0, 1.5}, {-1.0, 1.0}, axis, sense * kRateDegPerS, tilt)};
      e.wheel_surface = {1, 1, 0, 0};
      p.contact_case = ContactCase::kFront;
      e.arm.theta1_rad = 0.0;
    } else {
      e.surfaces = {Plane({-1.5, 1.5}, {0.0, 1.2}, axis, 0.0, tilt), Plane({-1.5, 1.5}, {-1.2, 0.0}, axis, sense * kRateDegPerS, tilt)};
      e.wheel_surface = {0, 1, 0, 1};
      p.contact_case = ContactCase::kRight;
      e.arm.theta1_rad = DegToRad(-30.0);
    }
    e.ee_force_N = f5;
    e.ee_surface = 2;
    p.experiment = e;
    out.push_back(p);
  };
  const Eigen::Matrix3d cross_up = slip::AttitudeMatrix({DegToRad(10.0), 0.0});
  const Eigen::Matrix3d cross_down = slip::AttitudeMatrix({DegToRad(-10.0), 0.0});
  const Eigen::Matrix3d nose_down = slip::AttitudeMatrix({0.0, DegToRad(10.0)});
  const Eigen::Matrix3d nose_up = slip::AttitudeMatrix({0.0, DegToRad(-10.0)});
  const Eigen::Vector3d Y = Eigen::Vector3d::UnitY(), X = Eigen::Vector3d::UnitX();
  for (double f5 : {0.0, 30.0}) {
    const std::string F = "-F" + std::to_string(static_cast<int>(f5));
    make("g" + F, "front pair on S2 pitching down, on a 10 deg cross-slope (left side up)", true, {DegToRad(10.0), 0.0},
         cross_up * Y, +1, f5);
    make("gm" + F, "front pair on S2 pitching down, on a 10 deg cross-slope (left side down)", true, {DegToRad(-10.0), 0.0},
         cross_down * Y, +1, f5);
    make("h" + F, "right pair on S2 rolling down, on a 10 deg longitudinal slope (nose down)", false, {0.0, DegToRad(10.0)},
         nose_down * X, +1, f5);
    make("hm" + F, "right pair on S2 rolling down, on a 10 deg longitudinal slope (nose up)", false, {0.0, DegToRad(-10.0)},
         nose_up * X, +1, f5);
    make("k" + F, "front pair on S2 turning in two directions (hinge 45 deg off Yw)", true, {}, Yawed(Y, 45.0), +1, f5);
    make("l" + F, "right pair on S2 turning in two directions (hinge 45 deg off Xw)", false, {}, Yawed(X, 45.0), +1, f5);
  }
  return out;
}

std::vector<Protocol> TipOverProtocols() {
  struct Arm {
    const char* id;
    const char* what;
    double theta1_deg;
    std::optional<double> d2_m;  // empty: d2c, the end effector in the contact plane
  };
  const Arm arms[] = {{"tip-ahead", "arm ahead", 0.0, std::nullopt},
                      {"tip-downhill", "arm swung downhill", -90.0, std::nullopt},
                      {"tip-uphill", "arm swung uphill", 90.0, std::nullopt},
                      {"tip-raised", "arm ahead and raised", 0.0, 0.0}};
  std::vector<Protocol> out;
  for (const Arm& a : arms) {
    Protocol p;
    p.id = a.id;
    SimExperiment e = Base(a.id);
    e.robot.cog.kd_m = 0.30;
    e.arm = {DegToRad(a.theta1_deg), a.d2_m.value_or(e.robot.arm_d2c_m)};
    // The closed form: the weight's line crosses the right (downhill) wheels' line.
    const double yg = e.robot.cog.kb_m + e.robot.cog.kr_m * std::sin(e.arm.theta1_rad);
    const double zg = e.robot.cog.kc * *e.arm.d2_m + e.robot.cog.kd_m;
    const double tip_deg = slip::RadToDeg(std::atan((0.5 * e.robot.track_m + yg) / zg));
    const double rate = 0.5, start = std::floor(tip_deg) - 4.0;
    e.surfaces = {Plane({-1.5, 1.5}, {-1.5, 1.5}, Eigen::Vector3d::UnitX(), rate, slip::Attitude{DegToRad(start), 0.0})};
    e.surfaces[0].mu_s = 1.0;
    e.duration_s = 8.0 / rate;
    e.wheel_surface = {1, 1, 0, 0};
    p.contact_case = ContactCase::kFront;
    char text[160];
    std::snprintf(text, sizeof text, "tall robot, %s, mu_s 1.0, rolling from %.0f deg: tips at %.2f deg (closed form)", a.what,
                  start, tip_deg);
    p.description = text;
    p.experiment = e;
    out.push_back(p);
  }
  return out;
}

Protocol SingleSurfaceOracle(double start_roll_deg, double rate_deg_s) {
  Protocol p;
  p.id = "oracle";
  p.description = "one plane, mu_s 0.522, rolling: slides at atan(0.522) = 27.56 deg";
  SimExperiment e = Base("oracle");
  e.surfaces = {Plane({-1.5, 1.5}, {-1.5, 1.5}, Eigen::Vector3d::UnitX(), rate_deg_s,
                      slip::Attitude{DegToRad(start_roll_deg), 0.0})};
  e.duration_s = (40.0 - start_roll_deg) / rate_deg_s;
  e.wheel_surface = {1, 1, 0, 0};  // the front pair is "S2" of the front case, on the same plane
  p.contact_case = ContactCase::kFront;  // with S1 = S2: all four wheels on one surface
  p.experiment = e;
  return p;
}

}  // namespace slipnav::validation
