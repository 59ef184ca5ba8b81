// The segment module: `slipnav segment` alone. It needs the perception library, the OctoMap and
// terrain-map writers and Cairo, but not OMPL, FCL or the planner, whose libraries make up most of
// what loading the commands module costs a process (docs/benchmarks.md, "Start-up"); the tool runs
// `segment` here and every other heavy command in the commands module (full_app.cc).

#include <CLI/CLI.hpp>

#include "commands.h"
#include "module_entry.h"

namespace slipnav::app {
namespace {

int RunSegmentCommandLine(int argc, char** argv) {
  CLI::App app{kToolSummary};
  app.set_version_flag("--version", std::string("slipnav ") + kVersion);
  app.require_subcommand(1, 1);
  const Command segment = AddSegment(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  return segment.run();
}

}  // namespace
}  // namespace slipnav::app

SLIPNAV_COMMANDS_MODULE_ENTRY(slipnav::app::RunSegmentCommandLine)
