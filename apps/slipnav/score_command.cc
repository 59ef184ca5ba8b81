// `slipnav score`: the spec's JSON interface on files and streams.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "slipnav/slip/io/robot_yaml.h"
#include "slipnav/slip/io/score_json.h"

namespace slipnav::app {
namespace {

bool IsBlank(const std::string& s) { return s.find_first_not_of(" \t\r\n") == std::string::npos; }

}  // namespace

int RunScore(const ScoreOptions& opt) {
  slip::io::ParseOptions parse;
  parse.reject_unknown_keys = !opt.allow_unknown_keys;
  if (!opt.robot_path.empty()) {
    try {
      parse.default_robot = slip::io::LoadRobotYaml(opt.robot_path);
    } catch (const std::exception& e) {
      std::cerr << "slipnav score: " << e.what() << "\n";
      return kExitUsage;
    }
  }
  std::istream* in = &std::cin;
  std::unique_ptr<std::ifstream> file;
  const std::string name = opt.input == "-" ? "<stdin>" : opt.input;
  if (opt.input != "-") {
    file = std::make_unique<std::ifstream>(opt.input);
    if (!*file) {
      std::cerr << "slipnav score: " << opt.input << ": cannot open\n";
      return kExitUsage;
    }
    in = file.get();
  }

  if (!opt.batch) {
    std::string text((std::istreambuf_iterator<char>(*in)), std::istreambuf_iterator<char>());
    bool valid = false;
    const std::string out = slip::io::ScoreJson(text, parse, &valid, opt.pretty);
    std::fwrite(out.data(), 1, out.size(), stdout);
    std::fputc('\n', stdout);
    if (!valid) {
      std::cerr << "slipnav score: " << name << ": invalid configuration (see \"problems\" in the result)\n";
      return kExitInvalidInput;
    }
    return kExitOk;
  }

  // Batch: one configuration per line, one result per line; output buffered in large blocks.
  std::ios::sync_with_stdio(false);
  std::string line, buffer;
  buffer.reserve(1 << 20);
  long line_no = 0, invalid = 0;
  while (std::getline(*in, line)) {
    ++line_no;
    if (IsBlank(line)) continue;
    bool valid = false;
    buffer += slip::io::ScoreJson(line, parse, &valid, false);
    buffer += '\n';
    if (!valid) {
      if (++invalid <= 20) std::cerr << "slipnav score: " << name << ":" << line_no << ": invalid configuration\n";
    }
    if (buffer.size() > (1 << 20) - 8192) {
      std::fwrite(buffer.data(), 1, buffer.size(), stdout);
      buffer.clear();
    }
  }
  std::fwrite(buffer.data(), 1, buffer.size(), stdout);
  std::fflush(stdout);
  if (invalid > 0) {
    std::cerr << "slipnav score: " << name << ": " << invalid << " of " << line_no
              << " lines invalid (their results have status invalid_input)\n";
    return kExitInvalidInput;
  }
  return kExitOk;
}

}  // namespace slipnav::app
