// slipnav — slip-aware planning for wheeled robots. The command-line entry point.
//
// The light commands (demo, score, margin, --help, --version) run here, in a process that loads the
// slip core and its file formats only: a script scoring one configuration pays a few milliseconds
// of start-up. The other commands are registered by name (for --help) and handed, with the whole
// command line, to the commands module (full_app.cc), which loads OMPL, FCL, the perception and
// the ROS bag libraries.

#include <CLI/CLI.hpp>

#include <vector>

#include "commands.h"
#include "commands_module.h"

int main(int argc, char** argv) {
  using namespace slipnav::app;
  CLI::App app{kToolSummary};
  app.set_version_flag("--version", std::string("slipnav ") + kVersion);
  app.require_subcommand(0, 1);
  const std::vector<Command> light = {AddDemo(app), AddScore(app), AddMargin(app)};
  // Placeholders of the module's commands: every argument after the name is the module's to parse
  // (their --help included).
  std::vector<CLI::App*> in_module;
  for (const auto& [name, summary] : {std::pair{"plan", kPlanSummary}, std::pair{"benchmark", kBenchmarkSummary},
                                      std::pair{"segment", kSegmentSummary}, std::pair{"generate", kGenerateSummary},
                                      std::pair{"costmap", kCostmapSummary}}) {
    CLI::App* cmd = app.add_subcommand(name, summary);
    cmd->set_help_flag();
    cmd->prefix_command();
    in_module.push_back(cmd);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  for (const CLI::App* cmd : in_module)
    if (cmd->parsed()) return RunInCommandsModule(cmd->get_name(), argc, argv);
  for (const Command& c : light)
    if (c.app->parsed()) return c.run();
  return light.front().run();  // no sub-command: the default job
}
