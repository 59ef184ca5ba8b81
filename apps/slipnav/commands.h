#pragma once
// Sub-commands of the slipnav command-line tool.

#include <string>

namespace slipnav::app {

struct DemoOptions {
  std::string robot_path;  // empty: the built-in Lazaro robot
};
int RunDemo(const DemoOptions& options);

struct ScoreOptions {
  std::string input{"-"};  // file or "-" for stdin
  bool batch{false};
  bool pretty{false};
  bool allow_unknown_keys{false};
  std::string robot_path;
};
int RunScore(const ScoreOptions& options);

// Exit codes shared by the sub-commands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;         // bad command line, unreadable file, bad robot file
inline constexpr int kExitInvalidInput = 2;  // a configuration was invalid_input

}  // namespace slipnav::app
