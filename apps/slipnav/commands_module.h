#pragma once
// Finding and running the commands module (full_app.cc) from the light `slipnav` tool.

#include <string>

namespace slipnav::app {

/// Loads the module of `command` and runs the whole command line there; its exit status. Where the
/// module is not found or does not load, prints where it was looked for and why, and returns
/// kExitUsage. The module is $SLIPNAV_COMMANDS_MODULE where set (the commands module, which runs
/// every command), else the one installed beside the tool (lib/slipnav/), else the one in the
/// tool's build folder: slipnav_segment.so for `segment`, slipnav_commands.so for the others.
int RunInCommandsModule(const std::string& command, int argc, char** argv);

}  // namespace slipnav::app
