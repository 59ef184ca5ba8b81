#pragma once
// Reading and segmenting a cloud for the commands that take --cloud (segment, plan).

#include <string>

#include "commands.h"
#include "slipnav/perception/pipeline.h"

namespace slipnav::app {

/// Reads `cloud_path` with the options' format/topic, applies the configuration file and the
/// gravity option, and runs the pipeline with progress on stderr. @throws on bad input.
perception::SegmentResult SegmentForCommand(const std::string& cloud_path, const SegmentOptions& options,
                                            perception::ReadReport* read_report);

}  // namespace slipnav::app
