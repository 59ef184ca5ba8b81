// `slipnav margin`: the general contact-set margin on a slipnav-contacts/1 JSON file.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "slipnav/slip/io/contact_json.h"

namespace slipnav::app {

int RunMargin(const MarginOptions& opt) {
  std::string text;
  const std::string name = opt.input == "-" ? "<stdin>" : opt.input;
  if (opt.input == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream f(opt.input);
    if (!f) {
      std::cerr << "slipnav margin: " << opt.input << ": cannot open\n";
      return kExitUsage;
    }
    text.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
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

}  // namespace slipnav::app
