#pragma once
/// @file
/// Robot description files (YAML, SI units; see data/robots/lazaro.yaml for the documented format).
/// yaml-cpp stays private to this target.

#include <string>
#include <string_view>

#include "slipnav/slip/robot_model.h"

namespace slipnav::slip::io {

/// Parses a robot description. @throws std::runtime_error naming `source_name`, the field and the
/// value on any problem (unknown key, missing field, wrong type, out-of-range value).
RobotModel ParseRobotYaml(std::string_view yaml_text, std::string_view source_name = "<robot yaml>");

/// Reads and parses a robot description file. @throws std::runtime_error naming the file.
RobotModel LoadRobotYaml(const std::string& path);

/// Writes a robot description that ParseRobotYaml reads back to the same values.
std::string RobotToYaml(const RobotModel& robot);

}  // namespace slipnav::slip::io
