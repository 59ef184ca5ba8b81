// Fuzz target of the friction-labels JSON reader (polygons with their own static friction).

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "fuzz_support.h"
#include "slipnav/maps/io/terrain_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipnav::maps;
  try {
    const FrictionLabels labels = io::FrictionLabelsFromJson(slipnav::fuzz::AsText(data, size), "fuzz");
    slipnav::fuzz::Require(std::isfinite(labels.default_mu_s) && labels.default_mu_s > 0.0, "default mu_s > 0");
    for (const auto& r : labels.regions)
      slipnav::fuzz::Require(std::isfinite(r.mu_s) && r.mu_s > 0.0, "region mu_s > 0");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
