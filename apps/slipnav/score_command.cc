// `slipnav score`: the JSON exchange format (slip-model.md §13) on files and streams.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "slipnav/common/parallel.h"
#include "slipnav/slip/io/robot_yaml.h"
#include "slipnav/slip/io/score_json.h"

namespace slipnav::app {
namespace {

bool IsBlank(const std::string& s) { return s.find_first_not_of(" \t\r\n") == std::string::npos; }

}  // namespace

int RunScore(const ScoreOptions& opt) {
  slip::io::ParseOptions parse;
  parse.reject_unknown_keys = !opt.allow_unknown_keys;
  using Model = slip::io::ParseOptions::Model;
  parse.model = opt.model == "paper"         ? Model::kPaper
                : opt.model == "mechanics"   ? Model::kMechanics
                : opt.model == "contact-set" ? Model::kContactSet
                                             : Model::kAsConfigured;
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

  // Batch: one configuration per line, one result per line, in the input's order. Lines are read
  // in blocks; a block's lines are scored on the threads (each result in its own slot), then
  // written in order, so that any thread count gives the same output.
  std::ios::sync_with_stdio(false);
  constexpr std::size_t kBlockLines = 4096;
  const int threads = ThreadCount(opt.threads);
  std::vector<std::string> lines, results;
  std::vector<char> valid;
  std::string buffer;
  buffer.reserve(1 << 20);
  long line_no = 0, invalid = 0;
  for (bool more = true; more;) {
    lines.clear();
    std::string line;
    while (lines.size() < kBlockLines && (more = static_cast<bool>(std::getline(*in, line)))) lines.push_back(line);
    results.assign(lines.size(), std::string());
    valid.assign(lines.size(), 1);
    ParallelFor(static_cast<std::int64_t>(lines.size()), threads, [&](std::int64_t i, int) {
      if (IsBlank(lines[static_cast<std::size_t>(i)])) return;
      bool ok = false;
      results[static_cast<std::size_t>(i)] = slip::io::ScoreJson(lines[static_cast<std::size_t>(i)], parse, &ok, false);
      valid[static_cast<std::size_t>(i)] = ok;
    });
    for (std::size_t i = 0; i < lines.size(); ++i) {
      ++line_no;
      if (IsBlank(lines[i])) continue;
      buffer += results[i];
      buffer += '\n';
      if (!valid[i] && ++invalid <= 20)
        std::cerr << "slipnav score: " << name << ":" << line_no << ": invalid configuration\n";
      if (buffer.size() > (1 << 20) - 8192) {
        std::fwrite(buffer.data(), 1, buffer.size(), stdout);
        buffer.clear();
      }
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

Command AddScore(CLI::App& app) {
  auto opt = std::make_shared<ScoreOptions>();
  CLI::App* cmd = app.add_subcommand(
      "score", "Evaluate configurations in the JSON of docs/slip-model.md §13.1; one JSON result per line");
  cmd->add_option("input", opt->input, "configuration file, or - for standard input")->capture_default_str();
  cmd->add_flag("--batch", opt->batch,
                "one configuration per line; an invalid line gets an invalid_input result and the rest go on");
  cmd->add_option("--threads", opt->threads, "--batch: threads scoring the lines, 0: one per core (the same output for any)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--pretty", opt->pretty, "indent the JSON result (single configuration)");
  cmd->add_option("--model", opt->model,
                  "evaluate every configuration with paper (δ by the rules), mechanics (δ from the static balance) "
                  "or contact-set (the general margin of its contacts: Isg is the margin; docs/contact-margin.md) "
                  "instead of its own options.delta")
      ->check(CLI::IsMember({"paper", "mechanics", "contact-set"}));
  cmd->add_flag("--allow-unknown-keys", opt->allow_unknown_keys,
                "ignore unknown keys, as the format's own rule does (docs/slip-model.md §9.1; default: reject them)");
  cmd->add_option("--robot", opt->robot_path, "robot description (YAML, SI units) giving the defaults of the robot block");
  cmd->footer(std::string(slip::io::ConfigFieldHelp()) +
              "\nEXIT STATUS: 0 every configuration valid (whatever its status); 1 usage or file error;\n"
              "2 some configuration invalid_input (the result says which field and why).\n");
  return {cmd, [opt] { return RunScore(*opt); }};
}

}  // namespace slipnav::app
