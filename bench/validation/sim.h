#pragma once
// The physics side of the validation: a robot built from the robot description, standing on rigid
// planar surfaces that rotate slowly about hinge lines, simulated with MuJoCo (slip-model.md §12.4–§12.7,
// the paper's protocol of Fig. 9). Nothing here knows the slip model.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slipnav/slip/conventions.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::validation {

// A rigid plane through the world origin (the hinge point), with initial attitude `initial`
// (conventions.h), turning about `axis_W` at `rate_rad_s`. Its extent is the rectangle
// x_range × y_range of its own frame (x along Xs, y along Ys, from the hinge point).
struct SimSurface {
  slip::Attitude initial{};
  Eigen::Vector3d axis_W{Eigen::Vector3d::UnitY()};
  double rate_rad_s{0.0};
  Eigen::Vector2d x_range{-1.0, 1.0}, y_range{-1.0, 1.0};
  double mu_s{0.5};
};

// Wheels, in the order of the robot's contact points.
enum Wheel { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };

struct SimExperiment {
  std::string name;
  slip::RobotModel robot{};       // geometry, weight and CoG constants
  slip::ArmState arm{};
  std::vector<SimSurface> surfaces;  // [0] = S1, [1] = S2 (optional)
  std::array<bool, 4> wheel_present{true, true, true, true};  // a lifted pair is left out
  std::array<int, 4> wheel_surface{0, 0, 0, 0};  // the surface (0 = S1, 1 = S2) each wheel stands on
  double ee_force_N{0.0};         // F5 applied as an external force normal to surface ee_surface
  int ee_surface{1};
  bool ee_contact{false};         // the end effector as a frictionless contact (two-wheel runs)
  double contact_radius_m{0.005}; // wheels as small spheres: point-like contacts
  // Each wheel's lowest point this far above the robot frame's contact plane (negative: below): a
  // real robot's unequal wheels. The model is not told.
  std::array<double, 4> wheel_dz_m{0.0, 0.0, 0.0, 0.0};
  double settle_s{0.5};           // before the surfaces start to turn
  double duration_s{30.0};        // turning time (the run stops 1 s after the onset of slip)
  double log_dt_s{0.01};
  double slide_speed_mps{0.06};   // onset of slip: a wheel slides faster than this (paper: 60 mm/s)
};

// What the engine reports at one logged instant.
struct SimSample {
  double t{0.0};                           // since the surfaces started turning [s]
  double turned_rad{0.0};                  // angle turned by the moving surface
  std::array<Eigen::Vector3d, 2> n_W{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()};  // surface normals
  double yaw_rad{0.0};                     // robot heading (removed before comparing)
  slip::Attitude robot{};                  // robot roll and pitch in its heading frame
  std::array<double, 2> normal_sum_N{};    // Σ normal force of the wheels on S1, S2
  std::array<Eigen::Vector3d, 2> friction_W{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // Σ friction on S1, S2 (W)
  std::array<double, 2> mu{};              // |friction| / normal, per pair
  std::array<std::optional<double>, 2> delta_rad{};  // friction direction in the surface plane
  std::array<int, 2> contacts{};           // wheel contacts on S1, S2
  int edge_contacts{0};                    // wheel contacts whose normal is > 5° off their plane's (a box edge)
  std::array<bool, 4> wheel_contact{};     // which wheels touch their surface: within 1 mm of its plane (geometry)
  // Each wheel's lowest point above its plane (negative: pressed in); 1e9 for a wheel left out.
  std::array<double, 4> wheel_gap_m{1e9, 1e9, 1e9, 1e9};
  // The same as the nominal robot would have it at the engine's pose (without wheel_dz_m): what a
  // model that knows the pose and the description, not the real wheels, computes.
  std::array<double, 4> nominal_gap_m{1e9, 1e9, 1e9, 1e9};
  std::array<Eigen::Vector3d, 4> wheel_force_W{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero()};  // each wheel's contact force on the robot (W) [N]
  double ee_normal_N{0.0};                 // end-effector contact force (two-wheel runs)
  double max_slide_mps{0.0};               // fastest wheel, relative to its surface
};

struct SimRun {
  std::vector<SimSample> samples;
  std::optional<size_t> onset;  // first sample where a wheel slides faster than slide_speed_mps
  std::string xml;              // the MJCF model that was simulated
};

// Builds the MJCF model of an experiment at t = 0 (the surfaces at their initial attitudes).
std::string BuildMjcf(const SimExperiment& e);

// Simulates an experiment. @throws std::runtime_error if MuJoCo rejects the model.
SimRun Simulate(const SimExperiment& e);

// The stress-free protocol: instead of turning the surfaces under the robot (which forces the
// rigid robot's contacts to move against each other, so that friction builds up that no static
// model of the pose can know), the surfaces are placed where they are after turning `turned_rad`,
// the robot is put on them (its pose fitted so that every contact touches, then raised drop_m),
// settles for settle_s and is held for hold_s; it slid if a wheel moved faster than slide_mps
// during the hold.
struct StaticTrialOptions {
  double settle_s{0.5};
  double hold_s{1.5};
  double slide_mps{0.01};
  double drop_m{0.0005};
};
struct StaticTrial {
  SimSample settled;          // at the end of the settling (turned_rad set to the trial's angle)
  bool slid{false};
  double max_slide_mps{0.0};  // during the hold (up to the first sample over slide_mps)
};
StaticTrial SimulateAt(const SimExperiment& e, double turned_rad, const StaticTrialOptions& options = {});

// The solver settings used, for the README and the summary (what and why).
std::string SolverSettings();

}  // namespace slipnav::validation
