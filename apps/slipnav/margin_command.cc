// `slipnav margin`: the general contact-set margin on a slipnav-contacts/1 JSON file.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "slipnav/common/read_file.h"
#include "slipnav/slip/io/contact_json.h"

namespace slipnav::app {

int RunMargin(const MarginOptions& opt) {
  std::string text;
  const std::string name = opt.input == "-" ? "<stdin>" : opt.input;
  if (opt.input == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    try {
      text = ReadFileToString(opt.input);
    } catch (const DataError& e) {
      std::cerr << "slipnav margin: " << e.what() << "\n";
      return kExitUsage;
    }
  }
  slip::io::ContactSetRequest req;
  try {
    req = slip::io::ParseContactSetJson(text);
  } catch (const std::invalid_argument& e) {
    std::cerr << "slipnav margin: " << name << ": " << e.what() << "\n";
    return kExitInvalidInput;
  }
  const slip::ContactMarginResult r = slip::EvaluateContactMargin(req.input, req.options);
  const std::string out = slip::io::ContactMarginToJson(r, opt.pretty);
  std::fwrite(out.data(), 1, out.size(), stdout);
  std::fputc('\n', stdout);
  if (r.status == slip::ContactMarginStatus::kInvalidInput) {
    std::cerr << "slipnav margin: " << name << ": " << r.message << "\n";
    return kExitInvalidInput;
  }
  return kExitOk;
}

Command AddMargin(CLI::App& app) {
  auto opt = std::make_shared<MarginOptions>();
  CLI::App* cmd = app.add_subcommand(
      "margin", "The general slip margin of any contact set (slipnav-contacts/1 JSON; docs/contact-margin.md)");
  cmd->add_option("input", opt->input, "contact-set file, or - for standard input")->capture_default_str();
  cmd->add_flag("--pretty", opt->pretty, "indent the JSON result");
  cmd->footer(
      "INPUT: {\"contacts\": [{\"point_m\": [x,y,z], \"normal\": [x,y,z], \"mu_s\": 0.6, \"surface\": 1}, ...],\n"
      "        \"force_N\": [x,y,z], \"moment_Nm\": [x,y,z], \"options\": {\"rho_tolerance\", \"rho_max\", \"normal_cap\"}}\n"
      "       one frame for every vector, SI units; mu_s 0 = frictionless; the load is the weight and any applied force.\n"
      "OUTPUT: {\"status\": ok|no_equilibrium|invalid_input, \"rho\", \"margin\" = clamp(1 - rho, 0, 1), \"forces_N\", ...}\n"
      "EXIT STATUS: 0 evaluated (ok or no_equilibrium); 1 usage or file error; 2 invalid input (the message names it).\n");
  return {cmd, [opt] { return RunMargin(*opt); }};
}

}  // namespace slipnav::app
