#pragma once
// The entry point every commands module exports, looked up by name (commands_module.cc): `version`
// is the tool's, checked against the module's own so that a tool never runs a module of another
// build.

#include <cstdio>
#include <string>

#include "commands.h"

#define SLIPNAV_COMMANDS_MODULE_ENTRY(run_command_line)                                                      \
  extern "C" __attribute__((visibility("default"))) int slipnav_commands_main(const char* version, int argc, \
                                                                              char** argv) {                 \
    if (std::string(version) != slipnav::app::kVersion) {                                                    \
      std::fprintf(stderr, "slipnav: the commands module is version %s, the tool %s: reinstall slipnav\n",   \
                   slipnav::app::kVersion, version);                                                         \
      return slipnav::app::kExitUsage;                                                                       \
    }                                                                                                        \
    return run_command_line(argc, argv);                                                                     \
  }
