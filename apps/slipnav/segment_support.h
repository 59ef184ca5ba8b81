#pragma once
// Reading and segmenting a cloud for the commands that take --cloud (segment, plan).

#include <memory>
#include <string>

#include "commands.h"
#include "slipnav/perception/pipeline.h"
#include "slipnav/planner/body_collision.h"

namespace slipnav::app {

/// Reads `cloud_path` with the options' format/topic, applies the configuration file and the
/// gravity option, and runs the pipeline with progress on stderr; the configuration it ran with goes
/// to `config_used` when given. @throws on bad input.
perception::SegmentResult SegmentForCommand(const std::string& cloud_path, const SegmentOptions& options,
                                            perception::ReadReport* read_report,
                                            perception::PerceptionConfig* config_used = nullptr);

/// Body collision against a segmented cloud's occupied cells at the configuration's OctoMap
/// resolution; null when nothing is occupied.
std::shared_ptr<const planner::BodyCollision> CloudCollision(const perception::SegmentResult& segment,
                                                            const perception::PerceptionConfig& config,
                                                            const slip::RobotModel& robot);

}  // namespace slipnav::app
