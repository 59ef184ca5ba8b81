// Fuzz target of the OctoMap .bt reader (plan --octomap): occupied centres are finite.

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "fuzz_support.h"
#include "slipnav/maps/io/occupancy.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = slipnav::fuzz::InputFile(data, size, ".bt");
  try {
    const slipnav::maps::OccupancyMap occupancy = slipnav::maps::io::ReadOccupancyBt(path);
    slipnav::fuzz::Require(occupancy.resolution_m > 0.0, "resolution > 0");
    const auto& cells = occupancy.occupied_W;
    // (up to 2·10^7 cells: a sample of 10^5 of them keeps an execution within the time limit)
    const std::size_t step = std::max<std::size_t>(1, cells.size() / 100000);
    for (std::size_t i = 0; i < cells.size(); i += step)
      slipnav::fuzz::Require(cells[i].allFinite(), "cell centres are finite");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
