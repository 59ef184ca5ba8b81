#pragma once
// The model side of the validation: feed the slip core what the engine reports at each instant
// (the robot attitude, as the paper fed its model the IMU attitude; the surfaces' attitudes in the
// robot's heading frame; the arm state and F5) and compare.

#include <optional>
#include <string>
#include <vector>

#include "sim.h"
#include "slipnav/slip/wheel_loads.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::validation {

// One variant of the model: how the x and y equations are combined, where δ comes from, or the
// general contact-set margin (slip/contact_margin.h) in place of the paper's cases.
struct ModelVariant {
  std::string name;
  slip::CombineMode combine{slip::CombineMode::kSum};
  bool delta_from_sim{false};  // δ1, δ2 measured in the engine instead of the paper's rules
  slip::DeltaModel delta_model{slip::DeltaModel::kRules};
  bool contact_set{false};     // EvaluateContactMargin on the robot's contacts, every kContactSetStride-th sample
};
// sum/rules (the paper), load/rules, sum/sim δ, load/sim δ, mechanics, contact_set.
std::vector<ModelVariant> Variants();
inline constexpr int kContactSetStride = 10;  // the contact-set margin costs ~1 ms: every 10th sample (0.025°)

// A validation run: an experiment and the slip-core case that describes it.
struct Protocol {
  std::string id;           // e.g. "a-F15"
  std::string description;
  SimExperiment experiment;
  slip::ContactCase contact_case{slip::ContactCase::kFront};
  slip::TwoWheelSupport two_wheel{};
  // What the contact-set model is told of the description's accuracy: each wheel's height may be
  // this far from the nominal robot's [m] (slip::ChassisSupportInput::height_uncertainty_m).
  double height_uncertainty_m{0.0};
};

// The engine's contacts deflect about 1 µm under a quarter of the weight (a resting robot's wheel
// gaps are −0.4 to −1.2 µm: solref 2 ms, solimp 0.95–0.99): the stiffness the contact-set
// variant's statics give its wheels.
inline constexpr double kEngineDeflection_m = 4e-6;

// Tip-over: where the engine's robot first lifts its uphill wheels (both of one side more than
// 1 mm off their plane, SimSample::wheel_contact), and where the model's tip-over margin
// (slip/tip_over.h), fed the engine's attitude as the slip core is, first reaches 0 — as turned
// angles [deg]. Empty: never.
std::optional<double> EngineTipOnsetDeg(const SimRun& run);
std::optional<double> ModelTipOnsetDeg(const Protocol& p, const SimRun& run);

// The slip core's input for one logged instant.
slip::SlipInput ModelInput(const Protocol& p, const SimSample& s, const ModelVariant& v);

// The statics of compliant contacts (slip/wheel_loads.h) for a model input: its four wheels'
// contacts and load in the robot frame, each wheel's ground `gap_m` below it (SimSample's
// nominal_gap_m or wheel_gap_m), the engine's contact stiffness.
slip::ChassisSupportInput EngineChassisSupport(const slip::SlipInput& in, const std::array<double, 4>& gap_m);

struct ErrorStats {
  int n{0};
  double mean{0}, stddev{0}, mape_pct{0};
};

struct VariantResult {
  std::vector<slip::SlipResult> results;  // one per sample
  // Turned angle where Isg first reaches 0; if it has not by the engine's onset, where the line
  // through its values 1° and 0° before that onset reaches 0 (the engine's states after the onset
  // are mid-slide, so the model is not judged on them), with onset_extrapolated set.
  std::optional<double> onset_deg;
  bool onset_extrapolated{false};
  ErrorStats normal_s1, normal_s2, mu_s1, mu_s2;
  int failures{0};                        // samples before the onset the model could not evaluate
  std::string main_failure;               // the most frequent failure status among them
};

struct RunResult {
  Protocol protocol;
  SimRun sim;
  std::optional<double> sim_onset_deg;
  std::vector<VariantResult> variants;  // in the order of Variants()
  double wall_s{0};
};

RunResult RunProtocol(const Protocol& p);

// Per-run CSV: one row per logged instant, the engine's and every variant's values.
std::string RunCsv(const RunResult& r);

// The stress-free protocol (SimulateAt): the robot settled on the surfaces held at each angle of a
// 1° grid up to max_turn_deg (stopping 3° after the engine's onset), then on a 0.1° grid in the
// degree below every onset found (the engine's and each variant's).
struct StaticPoint {
  double turned_deg{0.0};
  bool slid{false};
  SimSample settled;
  std::vector<slip::SlipResult> variants;  // in the order of Variants()
};
struct StaticRunResult {
  Protocol protocol;
  std::vector<StaticPoint> points;                  // by angle
  std::optional<double> sim_onset_deg;              // the first angle at which the robot slides
  std::vector<std::optional<double>> onset_deg;     // per variant: where its Isg reaches 0 (RunStatic)
  std::vector<double> isg_at_sim_onset;             // per variant: SafeIsg at the last pose at rest
  double wall_s{0};
};
StaticRunResult RunStatic(const Protocol& p, double max_turn_deg = 60.0);
std::string StaticCsv(const StaticRunResult& r);

}  // namespace slipnav::validation
