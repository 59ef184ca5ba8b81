#pragma once
// Costmap files: map_server maps (PGM + YAML) per heading and for the worst case, and the raw float
// layers (layers.f32 with layers.json), in one folder.

#include <string>

#include "slipnav/traversability/costmap.h"

namespace slipnav::traversability {

/// PGM value of a cell: round(255·Isg); unknown (no ground) is 0, lethal — a PGM has no alpha for
/// map_server's "unknown" in mode scale, and a navigation stack must not drive where there is no ground.
int CostmapPixel(float isg);

/// PGM value of a cell in the three-valued map: unknown (no ground) 205, lethal (Isg < threshold)
/// 0, free 254 — map_saver's values, which map_server reads in mode trinary (occupied_thresh 0.65,
/// free_thresh 0.196) as occupied, free and unknown (−1).
int TrinaryPixel(float isg, double threshold);
/// Writes DIR/worst.{pgm,yaml}, DIR/worst_trinary.{pgm,yaml} (the worst case with unknown apart
/// from lethal), DIR/heading_KK.{pgm,yaml} (KK = 00 … headings−1) and
/// DIR/layers.{f32,json}. In the YAML (negate 0, mode scale) occupied_thresh = 1 − threshold, so a
/// cell is lethal exactly where Isg < threshold; free_thresh = 0.1 (Isg > 0.9 is free).
/// @throws std::runtime_error naming the file that cannot be written.
void WriteCostmapFiles(const Costmap& costmap, double threshold, const std::string& dir);

}  // namespace slipnav::traversability
