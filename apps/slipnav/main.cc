// slipnav — slip-aware planning for wheeled robots. Command-line entry point: each sub-command
// registers its own options (commands.h); main() parses and runs the one given, or the default job.

#include <CLI/CLI.hpp>

#include <vector>

#include "commands.h"

int main(int argc, char** argv) {
  using namespace slipnav::app;
  CLI::App app{
      "slipnav: slip index of a wheeled robot crossing inclined surfaces (Garcia & Duarte 2025).\n"
      "Run without arguments for the default job (the paper's Tab. 4 obstacles and a roll sweep)."};
  app.set_version_flag("--version", std::string("slipnav 0.1.0"));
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
