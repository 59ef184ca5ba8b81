#pragma once
// PNG plots of the validation (Cairo).
#include <string>
#include <vector>

#include "compare.h"

namespace slipnav::validation {

// Isg of every model variant and the engine's sliding speed against time, for one run.
void PlotRun(const RunResult& r, const std::string& png_path);
// Predicted vs simulated onset angle over all runs that slid, one marker per variant.
void PlotOnsetScatter(const std::vector<RunResult>& runs, const std::string& png_path);

}  // namespace slipnav::validation
