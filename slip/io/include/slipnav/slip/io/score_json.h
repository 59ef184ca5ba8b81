#pragma once
/// @file
/// The JSON exchange format (docs/slip-model.md §13.1 configuration, §9.3
/// result). The file edge uses the paper's units: millimetres, newtons and degrees; the library
/// inside uses SI (conventions.h). nlohmann-json stays private to this target.

#include <string>
#include <string_view>
#include <vector>

#include "slipnav/slip/robot_model.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::slip::io {

struct ParseOptions {
  /// The exchange format's own rule (slip-model.md §9.1) ignores unknown keys. slipnav rejects them by default, naming the key, since a
  /// misspelt key (`"rol_deg"`) would otherwise silently take its default. false = that rule.
  bool reject_unknown_keys{true};
  /// Defaults for the `robot` block (e.g. from a robot YAML file); the JSON keys override them.
  RobotModel default_robot{};
  /// The model every configuration is evaluated with (`slipnav score --model`): kAsConfigured
  /// follows its own `options.delta`; kPaper and kMechanics override it with the rules or the static
  /// balance; kContactSet evaluates it by the contact-set margin (EvaluateSlipByContactSet).
  enum class Model { kAsConfigured, kPaper, kMechanics, kContactSet };
  Model model{Model::kAsConfigured};
};

/// A parsed configuration. `input` is meaningful only when `problems` is empty.
struct ParsedConfig {
  SlipInput input{};
  std::vector<std::string> problems;  ///< §9.1 messages, each naming the field and its value
  std::string case_json{"null"};      ///< the input `case` as JSON text, echoed into the result
};

/// Parses and validates one configuration (§9.1: structure, types, enumerations, hard limits).
/// Never throws; malformed JSON is a problem like any other.
ParsedConfig ParseConfig(std::string_view json_text, const ParseOptions& options = {});

/// Serialises a result as §9.3 prescribes: every key present, null where undefined, δ in degrees,
/// lengths of the diagnostics in mm. `case_json` is the echoed input case (ParsedConfig::case_json).
std::string ResultToJson(const SlipResult& result, std::string_view case_json, bool pretty = false);

/// The result JSON of an `invalid_input` configuration (primary fields only).
std::string InvalidResultJson(const std::vector<std::string>& problems, std::string_view case_json,
                              bool pretty = false);

/// Parse, evaluate and serialise one configuration; never throws. `ok` tells whether the input
/// was valid (the status is not invalid_input).
std::string ScoreJson(std::string_view json_text, const ParseOptions& options, bool* valid = nullptr,
                      bool pretty = false);

/// Writes a configuration in the §13.1 format (mm, degrees), e.g. to replay a failing test case.
std::string ConfigToJson(const SlipInput& input);

/// Help text listing every configuration and result field (used by `slipnav score --help`).
std::string_view ConfigFieldHelp();

}  // namespace slipnav::slip::io
