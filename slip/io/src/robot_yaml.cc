// Robot description files (YAML, SI units). Format: data/robots/lazaro.yaml.

#include "slipnav/slip/io/robot_yaml.h"
#include "slipnav/common/read_file.h"
#include "slipnav/common/errors.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace slipnav::slip::io {
namespace {

[[noreturn]] void Fail(std::string_view source, const std::string& msg) {
  throw DataError(std::string(source) + ": " + msg);
}

void CheckKeys(std::string_view source, const YAML::Node& node, const std::string& path,
               const std::set<std::string>& allowed) {
  if (!node.IsMap()) Fail(source, (path.empty() ? "document" : path) + ": must be a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key))
      Fail(source, (path.empty() ? "" : path + ".") + key + ": unknown key");
  }
}

double Number(std::string_view source, const YAML::Node& parent, const std::string& path, const char* key,
              std::optional<double> def = std::nullopt) {
  const std::string field = path.empty() ? key : path + "." + key;
  const YAML::Node n = parent[key];
  if (!n || n.IsNull()) {
    if (def) return *def;
    Fail(source, field + ": missing (required)");
  }
  if (!n.IsScalar()) Fail(source, field + ": must be a number");
  double x = 0.0;
  if (!YAML::convert<double>::decode(n, x) || !std::isfinite(x))
    Fail(source, field + " = '" + n.Scalar() + "': must be a finite number");
  return x;
}

void Positive(std::string_view source, const std::string& field, double x) {
  if (!(x > 0.0)) Fail(source, field + " = " + std::to_string(x) + ": must be > 0");
}

}  // namespace

RobotModel ParseRobotYaml(std::string_view text, std::string_view source) {
  YAML::Node doc;
  try {
    doc = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    Fail(source, std::string("malformed YAML: ") + e.what());
  }
  try {
    CheckKeys(source, doc, "", {"format", "name", "weight_N", "wheels", "arm", "cog", "placeholders"});
    if (const YAML::Node f = doc["format"]) {
      if (!f.IsScalar() || f.Scalar() != "slipnav-robot/1")
        Fail(source, "format: expected 'slipnav-robot/1'");
    }
    RobotModel r;
    r.name = doc["name"] && doc["name"].IsScalar() ? doc["name"].Scalar() : "robot";
    r.weight_N = Number(source, doc, "", "weight_N");
    Positive(source, "weight_N", r.weight_N);
    const YAML::Node wheels = doc["wheels"];
    if (!wheels) Fail(source, "wheels: missing (required)");
    CheckKeys(source, wheels, "wheels", {"x_front_m", "x_rear_m", "track_m", "radius_m"});
    r.x_front_m = Number(source, wheels, "wheels", "x_front_m");
    r.x_rear_m = Number(source, wheels, "wheels", "x_rear_m");
    r.track_m = Number(source, wheels, "wheels", "track_m");
    r.wheel_radius_m = Number(source, wheels, "wheels", "radius_m", 0.0);
    Positive(source, "wheels.x_front_m", r.x_front_m);
    Positive(source, "wheels.x_rear_m", r.x_rear_m);
    Positive(source, "wheels.track_m", r.track_m);
    if (r.wheel_radius_m < 0.0) Fail(source, "wheels.radius_m: must be >= 0");

    const YAML::Node arm = doc["arm"];
    r.has_arm = arm && !arm.IsNull();
    if (r.has_arm) {
      CheckKeys(source, arm, "arm", {"a1_m", "d2c_m"});
      r.arm_a1_m = Number(source, arm, "arm", "a1_m");
      Positive(source, "arm.a1_m", r.arm_a1_m);
      r.arm_d2c_m = Number(source, arm, "arm", "d2c_m");
    } else {
      r.arm_a1_m = 0.0;
      r.arm_d2c_m = 0.0;
    }
    const YAML::Node cog = doc["cog"];
    if (!cog) Fail(source, "cog: missing (required)");
    CheckKeys(source, cog, "cog", {"ka_m", "kb_m", "kc", "kd_m", "kr_m"});
    r.cog.ka_m = Number(source, cog, "cog", "ka_m");
    r.cog.kb_m = Number(source, cog, "cog", "kb_m", 0.0);
    r.cog.kd_m = Number(source, cog, "cog", "kd_m");
    // Without an arm the CoG does not move with it.
    r.cog.kc = Number(source, cog, "cog", "kc", r.has_arm ? std::nullopt : std::optional<double>(0.0));
    r.cog.kr_m = Number(source, cog, "cog", "kr_m", r.has_arm ? std::nullopt : std::optional<double>(0.0));

    r.placeholders = false;
    if (const YAML::Node ph = doc["placeholders"]) {
      if (!ph.IsSequence()) Fail(source, "placeholders: must be a list of field names");
      r.placeholders = ph.size() > 0;
    }
    return r;
  } catch (const YAML::Exception& e) {
    Fail(source, std::string("YAML error: ") + e.what());
  }
}

RobotModel LoadRobotYaml(const std::string& path) {
  return ParseRobotYaml(ReadFileToString(path, "robot description"), path);
}

std::string RobotToYaml(const RobotModel& r) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << "slipnav-robot/1";
  e << YAML::Key << "name" << YAML::Value << r.name;
  e << YAML::Key << "weight_N" << YAML::Value << r.weight_N;
  e << YAML::Key << "wheels" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "x_front_m" << YAML::Value << r.x_front_m;
  e << YAML::Key << "x_rear_m" << YAML::Value << r.x_rear_m;
  e << YAML::Key << "track_m" << YAML::Value << r.track_m;
  e << YAML::Key << "radius_m" << YAML::Value << r.wheel_radius_m;
  e << YAML::EndMap;
  if (r.has_arm) {
    e << YAML::Key << "arm" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "a1_m" << YAML::Value << r.arm_a1_m;
    e << YAML::Key << "d2c_m" << YAML::Value << r.arm_d2c_m;
    e << YAML::EndMap;
  }
  e << YAML::Key << "cog" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "ka_m" << YAML::Value << r.cog.ka_m;
  e << YAML::Key << "kb_m" << YAML::Value << r.cog.kb_m;
  e << YAML::Key << "kc" << YAML::Value << r.cog.kc;
  e << YAML::Key << "kd_m" << YAML::Value << r.cog.kd_m;
  e << YAML::Key << "kr_m" << YAML::Value << r.cog.kr_m;
  e << YAML::EndMap;
  e << YAML::Key << "placeholders" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  if (r.placeholders) e << "unspecified";
  e << YAML::EndSeq;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace slipnav::slip::io
