// Fuzz target of the contact-set reader (slipnav-contacts/1) and the general margin behind it:
// either std::invalid_argument, or a result whose margin, where present, lies in [0, 1], whose ρ is
// finite and ≥ 0, and which has one force per contact when evaluated.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_support.h"
#include "slipnav/slip/io/contact_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  slipnav::slip::io::ContactSetRequest req;
  try {
    req = slipnav::slip::io::ParseContactSetJson(std::string(slipnav::fuzz::AsText(data, size)));
  } catch (const std::invalid_argument&) {
    return 0;
  }
  req.options.rho_tolerance = std::max(req.options.rho_tolerance, 1e-9);  // keep each run short
  const slipnav::slip::ContactMarginResult r = slipnav::slip::EvaluateContactMargin(req.input, req.options);
  if (r.ok()) {
    slipnav::fuzz::Require(r.margin && *r.margin >= 0.0 && *r.margin <= 1.0, "the margin lies in [0, 1]");
    slipnav::fuzz::Require(r.rho && std::isfinite(*r.rho) && *r.rho >= 0.0, "rho is finite and >= 0");
    slipnav::fuzz::Require(r.force_N.size() == req.input.contacts.size(), "one force per contact");
    for (const auto& f : r.force_N) slipnav::fuzz::Require(f.allFinite(), "finite forces");
  } else {
    slipnav::fuzz::Require(!r.margin && !r.rho, "no margin without equilibrium");
    slipnav::fuzz::Require(!r.message.empty(), "a failure says why");
  }
  (void)slipnav::slip::io::ContactMarginToJson(r);
  return 0;
}
