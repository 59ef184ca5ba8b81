// The commands module: the whole command line, every command registered. The `slipnav` tool runs
// its light commands itself, `segment` in the segment module (segment_app.cc), and hands the
// others, with their arguments, to this module (main.cc), so that only they load OMPL, FCL, the
// perception and the ROS bag libraries.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "module_entry.h"

namespace slipnav::app {

int RunCommandLine(int argc, char** argv) {
  CLI::App app{kToolSummary};
  app.set_version_flag("--version", std::string("slipnav ") + kVersion);
  app.require_subcommand(0, 1);
  const std::vector<Command> commands = {AddDemo(app),      AddScore(app),   AddMargin(app),   AddPlan(app),
                                         AddBenchmark(app), AddSegment(app), AddGenerate(app), AddCostmap(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  for (const Command& c : commands)
    if (c.app->parsed()) return c.run();
  return commands.front().run();  // no sub-command: the default job
}

}  // namespace slipnav::app

SLIPNAV_COMMANDS_MODULE_ENTRY(slipnav::app::RunCommandLine)
