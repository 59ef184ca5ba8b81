// slip: the robot, the slip index Is over arrays of configurations, and the contact-set margin.

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "bindings.h"
#include "slipnav/common/parallel.h"
#include "slipnav/slip/contact_margin.h"
#include "slipnav/slip/io/robot_yaml.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename Enum, int N>
Enum EnumByName(const std::string& name, const std::string& what) {
  for (int i = 0; i < N; ++i)
    if (slip::ToString(static_cast<Enum>(i)) == name) return static_cast<Enum>(i);
  std::string known;
  for (int i = 0; i < N; ++i) known += (i ? ", " : "") + std::string(slip::ToString(static_cast<Enum>(i)));
  throw py::value_error(what + ": unknown value '" + name + "' (known: " + known + ")");
}

slip::SlipOptions ParseOptions(const std::string& delta_model, const std::string& combine, const std::string& rule4,
                               double horizontal_tol_rad) {
  slip::SlipOptions o;
  o.delta_model = DeltaModelOf(delta_model);
  if (combine != "sum" && combine != "load") throw py::value_error("combine: unknown value '" + combine + "' (known: sum, load)");
  o.combine = combine == "load" ? slip::CombineMode::kLoad : slip::CombineMode::kSum;
  if (rule4 != "conditional" && rule4 != "always")
    throw py::value_error("rule4: unknown value '" + rule4 + "' (known: conditional, always)");
  o.rule4 = rule4 == "always" ? slip::Rule4Mode::kAlways : slip::Rule4Mode::kConditional;
  o.horizontal_tol_rad = horizontal_tol_rad;
  return o;
}

// The configuration keys of score(), with their defaults (SI units, radians).
const std::vector<std::pair<std::string, double>>& ScoreKeys() {
  static const std::vector<std::pair<std::string, double>> keys = {
      {"s1_roll_rad", 0.0},    {"s1_pitch_rad", 0.0},    {"s1_mu_s", 0.5},      {"s2_roll_rad", 0.0},
      {"s2_pitch_rad", 0.0},   {"s2_mu_s", 0.5},         {"robot_roll_rad", 0.0}, {"robot_pitch_rad", 0.0},
      {"arm_theta1_rad", 0.0}, {"arm_d2_m", kNaN},       {"ee_force_N", 0.0},   {"ee_surface", 1.0},
      {"support_surface", 1.0}};
  return keys;
}

struct ScoreArrays {
  std::vector<double> is1, is2, isg, delta1, delta2, f5;
  std::vector<std::int8_t> status;
  std::vector<std::uint8_t> beyond, reversed;
};

// Evaluates configuration i of the columns (no Python objects: runs without the GIL).
void ScoreOne(const std::map<std::string, std::vector<double>>& col, size_t i, slip::SlipInput in, ScoreArrays* out) {
  auto at = [&](const char* k) { return col.at(k)[i]; };
  in.surfaces[0] = {{at("s1_roll_rad"), at("s1_pitch_rad")}, at("s1_mu_s")};
  in.surfaces[1] = {{at("s2_roll_rad"), at("s2_pitch_rad")}, at("s2_mu_s")};
  in.robot_attitude = {at("robot_roll_rad"), at("robot_pitch_rad")};
  in.arm.theta1_rad = at("arm_theta1_rad");
  in.arm.d2_m = std::isnan(at("arm_d2_m")) ? std::nullopt : std::optional<double>(at("arm_d2_m"));
  in.ee.force_N = at("ee_force_N");
  in.ee.surface = static_cast<int>(at("ee_surface"));
  in.two_wheel.surface = static_cast<int>(at("support_surface"));
  const slip::SlipResult r = slip::EvaluateSlip(in);
  out->status[i] = static_cast<std::int8_t>(r.status);
  out->is1[i] = r.Is1.value_or(kNaN);
  out->is2[i] = r.Is2.value_or(kNaN);
  out->isg[i] = r.Isg.value_or(kNaN);
  out->delta1[i] = r.delta1_rad.value_or(kNaN);
  out->delta2[i] = r.delta2_rad.value_or(kNaN);
  out->f5[i] = r.F5_N.value_or(kNaN);
  out->beyond[i] = r.beyond_limit;
  out->reversed[i] = r.friction_reversed;
}

template <typename T>
py::array_t<T> ToArray(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::dict Score(const py::dict& config, const std::string& contact_case, const slip::RobotModel& robot,
               const std::string& support_pair, const std::string& delta_model, const std::string& combine,
               const std::string& rule4, double horizontal_tol_rad, int threads) {
  std::vector<std::pair<std::string, py::handle>> given;
  for (const auto& item : config) {
    const std::string key = py::str(item.first);
    bool known = false;
    for (const auto& k : ScoreKeys()) known |= k.first == key;
    if (!known) {
      std::string names;
      for (const auto& k : ScoreKeys()) names += (names.empty() ? "" : ", ") + k.first;
      throw py::value_error("score: unknown key '" + key + "' (known: " + names + ")");
    }
    given.emplace_back(key, item.second);
  }
  const size_t n = CommonLength(given);
  std::map<std::string, std::vector<double>> col;
  for (const auto& [key, def] : ScoreKeys())
    col[key] = config.contains(key) ? BroadcastDoubles(config[key.c_str()], n, key) : std::vector<double>(n, def);
  slip::SlipInput base;
  base.contact_case = EnumByName<slip::ContactCase, 5>(contact_case, "contact_case");
  base.robot = robot;
  base.two_wheel.pair = EnumByName<slip::SupportPair, 4>(support_pair, "support_pair");
  base.options = ParseOptions(delta_model, combine, rule4, horizontal_tol_rad);
  ScoreArrays out;
  for (auto* v : {&out.is1, &out.is2, &out.isg, &out.delta1, &out.delta2, &out.f5}) v->resize(n);
  out.status.resize(n);
  out.beyond.resize(n);
  out.reversed.resize(n);
  if (threads < 0) throw py::value_error("threads = " + std::to_string(threads) + ": must be >= 0 (0: one per core)");
  {
    py::gil_scoped_release release;
    // Each configuration's results in its own slots: the same arrays for any thread count.
    ParallelFor(static_cast<std::int64_t>(n), n < 1024 ? 1 : ThreadCount(threads),
                [&](std::int64_t i, int) { ScoreOne(col, static_cast<size_t>(i), base, &out); });
  }
  py::dict d;
  d["Is1"] = ToArray(out.is1);
  d["Is2"] = ToArray(out.is2);
  d["Isg"] = ToArray(out.isg);
  d["status"] = ToArray(out.status);
  d["delta1_rad"] = ToArray(out.delta1);
  d["delta2_rad"] = ToArray(out.delta2);
  d["F5_N"] = ToArray(out.f5);
  d["beyond_limit"] = ToArray(out.beyond).attr("astype")("bool");
  d["friction_reversed"] = ToArray(out.reversed).attr("astype")("bool");
  return d;
}

py::dict ContactMargin(const py::object& points, const py::object& normals, const py::handle& mu_s,
                       const Eigen::Vector3d& force_N, const Eigen::Vector3d& moment_Nm) {
  const auto p = ArrayToPoints<double>(points, "points");
  const auto nrm = ArrayToPoints<double>(normals, "normals");
  if (nrm.size() != p.size()) throw py::value_error("normals: one per point expected");
  const std::vector<double> mu = BroadcastDoubles(mu_s, p.size(), "mu_s");
  slip::ContactMarginInput in;
  for (size_t i = 0; i < p.size(); ++i) in.contacts.push_back({p[i], nrm[i], mu[i], static_cast<int>(i)});
  in.force_N = force_N;
  in.moment_Nm = moment_Nm;
  slip::ContactMarginResult r;
  {
    py::gil_scoped_release release;
    r = slip::EvaluateContactMargin(in);
  }
  py::dict d;
  d["status"] = std::string(slip::ToString(r.status));
  d["message"] = r.message;
  d["rho"] = r.rho ? py::cast(*r.rho) : py::none();
  d["margin"] = r.margin ? py::cast(*r.margin) : py::none();
  d["beyond_limit"] = r.beyond_limit;
  d["forces_N"] = PointsToArray(r.force_N);
  d["fraction"] = ToArray(r.fraction);
  d["residual_N"] = r.residual_N;
  return d;
}

void BindRobot(py::module_& m) {
  py::class_<slip::RobotModel>(m, "Robot", "A four-wheel skid-steer robot with an optional arm (SI units); "
                                           "default: Lazaro, the paper's robot")
      .def(py::init<>())
      .def_readwrite("name", &slip::RobotModel::name)
      .def_readwrite("weight_N", &slip::RobotModel::weight_N)
      .def_readwrite("x_front_m", &slip::RobotModel::x_front_m)
      .def_readwrite("x_rear_m", &slip::RobotModel::x_rear_m)
      .def_readwrite("track_m", &slip::RobotModel::track_m)
      .def_readwrite("wheel_radius_m", &slip::RobotModel::wheel_radius_m)
      .def_readwrite("has_arm", &slip::RobotModel::has_arm)
      .def_readwrite("arm_a1_m", &slip::RobotModel::arm_a1_m)
      .def_readwrite("arm_d2c_m", &slip::RobotModel::arm_d2c_m)
      .def_property_readonly("wheelbase_m", &slip::RobotModel::wheelbase_m)
      .def_static("from_yaml", [](const std::string& text) { return slip::io::ParseRobotYaml(text); },
                  py::arg("text"), "A robot from the text of a robot YAML file")
      .def("to_yaml", [](const slip::RobotModel& r) { return slip::io::RobotToYaml(r); })
      .def("__repr__", [](const slip::RobotModel& r) { return "<slipnav.Robot '" + r.name + "'>"; });
  m.def("load_robot", &slip::io::LoadRobotYaml, py::arg("path"), "Reads a robot YAML file (data/robots/)");
}

}  // namespace

void BindSlip(py::module_& m) {
  BindRobot(m);
  std::vector<std::string> cases, statuses;
  for (int i = 0; i < 5; ++i) cases.emplace_back(slip::ToString(static_cast<slip::ContactCase>(i)));
  for (int i = 0; i <= static_cast<int>(slip::SlipStatus::kEeTension); ++i)
    statuses.emplace_back(slip::ToString(static_cast<slip::SlipStatus>(i)));
  m.attr("CONTACT_CASES") = cases;
  m.attr("SLIP_STATUSES") = statuses;
  m.def("score", &Score, py::arg("config"), py::kw_only(), py::arg("contact_case") = "front",
        py::arg("robot") = slip::RobotModel{}, py::arg("support_pair") = "rear", py::arg("delta_model") = "rules",
        py::arg("combine") = "sum", py::arg("rule4") = "conditional",
        py::arg("horizontal_tol_rad") = slip::DegToRad(1.0), py::arg("threads") = 0,
        "The slip index of every configuration of `config`, on `threads` threads (0: one per core; the "
        "same arrays for any count), a dict of numbers or equal-length arrays "
        "(missing keys take their defaults). Returns a dict of arrays: Is1, Is2, Isg (NaN where the "
        "model gives none), status (an index into SLIP_STATUSES), delta1_rad, delta2_rad, F5_N, "
        "beyond_limit, friction_reversed.");
  m.def("contact_margin", &ContactMargin, py::arg("points"), py::arg("normals"), py::arg("mu_s"), py::arg("force_N"),
        py::arg("moment_Nm") = Eigen::Vector3d::Zero().eval(),
        "The contact-set margin (docs/contact-margin.md) of point contacts (N, 3) with their unit normals "
        "(N, 3) and friction (a number or N), under the external force and moment about the origin.");
}

}  // namespace slipnav::python
