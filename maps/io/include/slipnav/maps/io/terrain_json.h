#pragma once
/// @file
/// The terrain-map file format `slipnav-terrain/1` (JSON) and the friction-labels format
/// `slipnav-friction/1`. Documented in docs/terrain-map-format.md. SI units and radians, as inside
/// the library, so that a map round-trips exactly (every double is written with enough digits to be
/// read back bit for bit). nlohmann-json stays private.

#include <string>
#include <string_view>
#include <vector>

#include "slipnav/maps/terrain_map.h"

namespace slipnav::maps::io {

/// Writes the map (surfaces, edges, pairs and the index options).
std::string TerrainMapToJson(const TerrainMap& map);
/// The same text for the map that `parts` would make (a crop sent elsewhere is read there, and its
/// index built there only).
std::string TerrainMapToJson(const TerrainMapParts& parts);
/// Reads a map. @throws std::runtime_error naming `source`, the field and the value on any problem.
TerrainMap TerrainMapFromJson(std::string_view json_text, std::string_view source = "<terrain map>");

void SaveTerrainMap(const TerrainMap& map, const std::string& path);  ///< @throws std::runtime_error
TerrainMap LoadTerrainMap(const std::string& path);                    ///< @throws std::runtime_error

FrictionLabels FrictionLabelsFromJson(std::string_view json_text, std::string_view source = "<friction labels>");
FrictionLabels LoadFrictionLabels(const std::string& path);  ///< @throws std::runtime_error

}  // namespace slipnav::maps::io
