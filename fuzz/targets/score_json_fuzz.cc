// Fuzz target of the score JSON reader (slip-model.md §13.1): never throws, always answers a JSON object
// whose indices, where present, lie in [0, 1].

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "slipnav/slip/io/score_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bool valid = false;
  const std::string out = slipnav::slip::io::ScoreJson(slipnav::fuzz::AsText(data, size), {}, &valid);
  const nlohmann::json j = nlohmann::json::parse(out, nullptr, /*allow_exceptions=*/false);
  slipnav::fuzz::Require(j.is_object(), "the answer is a JSON object");
  for (const char* key : {"Is1", "Is2", "Isg"}) {
    if (!j.contains(key) || j[key].is_null()) continue;
    slipnav::fuzz::Require(j[key].is_number(), "an index is a number or null");
    const double v = j[key].get<double>();
    slipnav::fuzz::Require(v >= 0.0 && v <= 1.0, "an index lies in [0, 1]");
  }
  return 0;
}
