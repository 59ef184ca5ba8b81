// Fuzz target of the perception configuration YAML reader: a parsed configuration validates.

#include <cstdint>
#include <stdexcept>

#include "fuzz_support.h"
#include "slipnav/perception/pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipnav::perception;
  try {
    const PerceptionConfig config = PerceptionConfigFromYaml(slipnav::fuzz::AsText(data, size), "fuzz");
    ValidatePerceptionConfig(config);
    // What was read writes back to YAML that reads again and validates, with the same gravity mode
    // (not bit for bit: an up vector is normalised on every read).
    const PerceptionConfig again = PerceptionConfigFromYaml(PerceptionConfigToYaml(config));
    ValidatePerceptionConfig(again);
    slipnav::fuzz::Require(again.gravity.mode == config.gravity.mode && again.voxel_m == config.voxel_m,
                           "a configuration written and read back keeps its values");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
