#pragma once
// Reading and segmenting a cloud for the commands that take one (segment, plan, benchmark, costmap).

#include <memory>
#include <string>

#include "commands.h"

namespace CLI {
class App;
}
#include "slipnav/perception/pipeline.h"

namespace slipnav::app {

/// Reads `cloud_path` with the options' format/topic, applies the configuration file and the
/// gravity option, and runs the pipeline with progress on stderr; the configuration it ran with goes
/// to `config_used` when given. @throws on bad input.
perception::SegmentResult SegmentForCommand(const std::string& cloud_path, const SegmentOptions& options,
                                            perception::ReadReport* read_report,
                                            perception::PerceptionConfig* config_used = nullptr);

/// --units, --scale, --origin, the bag's TF and its window of time on `cmd`;
/// `window_as_start_end`: the bag window is also --start/--end (where those do not name poses).
void AddCloudFrameOptions(CLI::App* cmd, CloudFrameOptions* o, bool window_as_start_end);

/// A shipped sample scene file (maps/data/scenes), from the source tree or the installed data.
std::string DefaultScenePath(const std::string& name);

}  // namespace slipnav::app
