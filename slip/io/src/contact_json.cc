// slipnav-contacts/1: contact sets for the general margin (contact_json.h).

#include "slipnav/slip/io/contact_json.h"

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace slipnav::slip::io {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument("contact set: " + what); }

double Number(const json& j, const std::string& where) {
  if (!j.is_number()) Fail(where + ": expected a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(where + ": not finite");
  return v;
}

Eigen::Vector3d Vec3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) Fail(where + ": expected [x, y, z], got " + j.dump());
  return {Number(j[0], where + "[0]"), Number(j[1], where + "[1]"), Number(j[2], where + "[2]")};
}

void OnlyKeys(const json& j, std::initializer_list<const char*> keys, const std::string& where) {
  for (const auto& [k, v] : j.items()) {
    bool known = false;
    for (const char* key : keys) known |= k == key;
    if (!known) Fail(where + "unknown key \"" + k + "\"");
  }
}

}  // namespace

ContactSetRequest ParseContactSetJson(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e999
    Fail(std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) Fail("expected a JSON object");
  OnlyKeys(j, {"format", "contacts", "force_N", "moment_Nm", "options"}, "");
  if (j.contains("format") && j["format"] != "slipnav-contacts/1")
    Fail("format: expected \"slipnav-contacts/1\", got " + j["format"].dump());
  ContactSetRequest r;
  if (!j.contains("contacts") || !j["contacts"].is_array()) Fail("contacts: expected an array of contacts");
  for (std::size_t i = 0; i < j["contacts"].size(); ++i) {
    const json& c = j["contacts"][i];
    const std::string where = "contacts[" + std::to_string(i) + "]";
    if (!c.is_object()) Fail(where + ": expected an object");
    OnlyKeys(c, {"point_m", "normal", "mu_s", "surface"}, where + ": ");
    for (const char* key : {"point_m", "normal", "mu_s"})
      if (!c.contains(key)) Fail(where + ": missing \"" + key + "\"");
    PointContact p;
    p.point_m = Vec3(c["point_m"], where + ".point_m");
    const Eigen::Vector3d n = Vec3(c["normal"], where + ".normal");
    if (!(n.norm() > 1e-12)) Fail(where + ".normal: zero vector");
    p.normal = n.normalized();
    p.mu_s = Number(c["mu_s"], where + ".mu_s");
    if (c.contains("surface")) {
      if (!c["surface"].is_number_integer()) Fail(where + ".surface: expected an integer, got " + c["surface"].dump());
      p.surface = c["surface"].get<int>();
    }
    r.input.contacts.push_back(p);
  }
  for (const char* key : {"force_N", "moment_Nm"})
    if (!j.contains(key)) Fail(std::string("missing \"") + key + "\"");
  r.input.force_N = Vec3(j["force_N"], "force_N");
  r.input.moment_Nm = Vec3(j["moment_Nm"], "moment_Nm");
  if (j.contains("options")) {
    const json& o = j["options"];
    if (!o.is_object()) Fail("options: expected an object");
    OnlyKeys(o, {"rho_tolerance", "rho_max", "normal_cap"}, "options: ");
    if (o.contains("rho_tolerance")) r.options.rho_tolerance = Number(o["rho_tolerance"], "options.rho_tolerance");
    if (o.contains("rho_max")) r.options.rho_max = Number(o["rho_max"], "options.rho_max");
    if (o.contains("normal_cap")) r.options.normal_cap = Number(o["normal_cap"], "options.normal_cap");
  }
  return r;
}

std::string ContactMarginToJson(const ContactMarginResult& m, bool pretty) {
  json j;
  j["status"] = std::string(ToString(m.status));
  j["message"] = m.message;
  j["rho"] = m.rho ? json(*m.rho) : json(nullptr);
  j["margin"] = m.margin ? json(*m.margin) : json(nullptr);
  j["beyond_limit"] = m.beyond_limit;
  j["forces_N"] = json::array();
  for (const auto& f : m.force_N) j["forces_N"].push_back({f.x(), f.y(), f.z()});
  j["fractions"] = m.fraction;
  j["residual_N"] = m.residual_N;
  j["newton_steps"] = m.newton_steps;
  return j.dump(pretty ? 2 : -1);
}

}  // namespace slipnav::slip::io
