// Fuzz target of the terrain-map JSON reader: any bytes are a map that round-trips exactly, or a
// std::runtime_error naming the field; never a crash, a leak, a hang or another exception.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_support.h"
#include "slipnav/maps/io/terrain_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipnav::maps;
  try {
    const TerrainMap map = io::TerrainMapFromJson(slipnav::fuzz::AsText(data, size), "fuzz");
    const std::string json = io::TerrainMapToJson(map);
    slipnav::fuzz::Require(io::TerrainMapToJson(io::TerrainMapFromJson(json)) == json,
                           "a map that was read writes back and reads again to the same JSON");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
