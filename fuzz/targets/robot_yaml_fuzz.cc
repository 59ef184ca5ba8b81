// Fuzz target of the robot YAML reader: a parsed robot is one the slip core accepts.

#include <cstdint>
#include <stdexcept>

#include "fuzz_support.h"
#include "slipnav/slip/io/robot_yaml.h"
#include "slipnav/slip/slip_index.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipnav::slip;
  try {
    SlipInput in;
    in.robot = io::ParseRobotYaml(slipnav::fuzz::AsText(data, size), "fuzz");
    if (!in.robot.has_arm) in.ee.force_N = 0.0;
    slipnav::fuzz::Require(ValidateInput(in).empty(), "a parsed robot passes the core's validation");
    const SlipResult r = EvaluateSlip(in);
    slipnav::fuzz::Require(!r.Isg || (*r.Isg >= 0.0 && *r.Isg <= 1.0), "Isg in [0, 1]");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
