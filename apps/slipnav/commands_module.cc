// The commands module, found relative to the running executable (not to the working folder), and
// loaded only when a command needs it.

#include "commands_module.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"

namespace slipnav::app {
namespace {

// `segment` runs in the segment module, which loads no planning library; every other command in
// the commands module (which also has `segment`: $SLIPNAV_COMMANDS_MODULE runs them all).
std::vector<std::string> Candidates(const std::string& command) {
  if (const char* env = std::getenv("SLIPNAV_COMMANDS_MODULE"); env && *env) return {env};
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path dir = ec ? std::filesystem::path(".") : exe.parent_path();
  if (command == "segment")
    return {(dir / SLIPNAV_SEGMENT_MODULE_FROM_BINDIR).lexically_normal().string(),
            (dir / SLIPNAV_SEGMENT_MODULE_NAME).string()};
  return {(dir / SLIPNAV_COMMANDS_MODULE_FROM_BINDIR).lexically_normal().string(),
          (dir / SLIPNAV_COMMANDS_MODULE_NAME).string()};
}

}  // namespace

int RunInCommandsModule(const std::string& command, int argc, char** argv) {
  using Entry = int (*)(const char*, int, char**);
  std::string tried;
  for (const std::string& path : Candidates(command)) {
    if (!std::filesystem::exists(path)) {
      tried += "; " + path + ": not found";
      continue;
    }
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      tried += "; " + std::string(dlerror());  // names the file
      continue;
    }
    const auto entry = reinterpret_cast<Entry>(dlsym(module, "slipnav_commands_main"));
    if (!entry) {
      tried += "; " + path + ": no slipnav_commands_main (not a slipnav commands module)";
      continue;
    }
    // The module stays loaded: what it registered at exit (its libraries' destructors) runs then.
    return entry(kVersion, argc, argv);
  }
  std::fprintf(stderr, "slipnav: cannot load the commands module that runs '%s' (%s)\n", command.c_str(),
               tried.empty() ? "" : tried.c_str() + 2);
  return kExitUsage;
}

}  // namespace slipnav::app
