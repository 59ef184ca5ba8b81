#pragma once
// The model side of the validation: feed the slip core what the engine reports at each instant
// (the robot attitude, as the paper fed its model the IMU attitude; the surfaces' attitudes in the
// robot's heading frame; the arm state and F5) and compare.

#include <optional>
#include <string>
#include <vector>

#include "sim.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::validation {

// One variant of the model: how the x and y equations are combined, and where δ comes from.
struct ModelVariant {
  std::string name;
  slip::CombineMode combine{slip::CombineMode::kSum};
  bool delta_from_sim{false};  // δ1, δ2 measured in the engine instead of the paper's rules
};
std::vector<ModelVariant> Variants();  // sum/rules (the paper), load/rules, sum/sim δ, load/sim δ

// A validation run: an experiment and the slip-core case that describes it.
struct Protocol {
  std::string id;           // e.g. "a-F15"
  std::string description;
  SimExperiment experiment;
  slip::ContactCase contact_case{slip::ContactCase::kFront};
  slip::TwoWheelSupport two_wheel{};
};

// The slip core's input for one logged instant.
slip::SlipInput ModelInput(const Protocol& p, const SimSample& s, const ModelVariant& v);

struct ErrorStats {
  int n{0};
  double mean{0}, stddev{0}, mape_pct{0};
};

struct VariantResult {
  std::vector<slip::SlipResult> results;  // one per sample
  std::optional<double> onset_deg;        // turned angle where Isg first reaches 0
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

}  // namespace slipnav::validation
