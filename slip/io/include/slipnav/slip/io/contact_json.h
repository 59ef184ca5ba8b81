#pragma once
/// @file
/// The JSON of a contact set for the general contact-set margin (slip/contact_margin.h,
/// docs/contact-margin.md), read and written by `slipnav margin`. Format `slipnav-contacts/1`:
///
///     {"format": "slipnav-contacts/1",            (optional)
///      "contacts": [{"point_m": [x, y, z], "normal": [x, y, z], "mu_s": 0.6, "surface": 1}, ...],
///      "force_N": [x, y, z], "moment_Nm": [x, y, z],
///      "options": {"rho_tolerance": 1e-9, "rho_max": 100, "normal_cap": 5}}   (optional)
///
/// One frame for every vector (any), SI units. `normal` need not be unit length (it is normalised);
/// `mu_s` 0 is a frictionless contact; `surface` (an integer, default 0) is only reported back.

#include <string>

#include "slipnav/slip/contact_margin.h"

namespace slipnav::slip::io {

struct ContactSetRequest {
  ContactMarginInput input;
  ContactMarginOptions options;
};

/// @throws std::invalid_argument naming the key and the value for malformed JSON, a missing or
///         unknown key, a wrong type, a non-finite number or a zero normal.
ContactSetRequest ParseContactSetJson(const std::string& text);

/// {"status", "message", "rho", "margin", "beyond_limit", "forces_N", "fractions", "residual_N",
/// "newton_steps"}; rho and margin are null unless status is "ok".
std::string ContactMarginToJson(const ContactMarginResult& result, bool pretty = false);

}  // namespace slipnav::slip::io
