// JSON configuration (slip-model.md §13.1) → SlipInput, and SlipResult → JSON (slip-model.md §9.3).

#include "slipnav/slip/io/score_json.h"

#include "slipnav/slip/contact_margin.h"

#include <cmath>
#include <optional>
#include <initializer_list>
#include <sstream>

#include <nlohmann/json.hpp>

namespace slipnav::slip::io {
namespace {

using nlohmann::json;

double MmToM(double mm) { return mm / 1000.0; }
double MToMm(double m) { return m * 1000.0; }

std::string Show(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// Collects the problems of one configuration while reading it.
class Reader {
 public:
  explicit Reader(const ParseOptions& opt) : opt_(opt) {}
  std::vector<std::string> problems;

  // A block: absent/null → nullptr; present but not an object → problem, nullptr.
  const json* Block(const json& parent, const char* key, const std::string& path) {
    auto it = parent.find(key);
    if (it == parent.end() || it->is_null()) return nullptr;
    if (!it->is_object()) {
      problems.push_back(path + " = " + Show(*it) + ": must be an object");
      return nullptr;
    }
    return &*it;
  }

  void CheckKeys(const json* obj, const std::string& path, std::initializer_list<const char*> allowed) {
    if (!obj || !opt_.reject_unknown_keys) return;
    for (auto it = obj->begin(); it != obj->end(); ++it) {
      bool known = false;
      for (const char* k : allowed) known = known || it.key() == k;
      if (!known)
        problems.push_back((path.empty() ? "" : path + ".") + it.key() +
                           ": unknown key (see `slipnav score --help`)");
    }
  }

  // A number: absent/null → default; otherwise a finite JSON number.
  double Number(const json* obj, const char* key, const std::string& path, double def, bool* given = nullptr) {
    if (given) *given = false;
    if (!obj) return def;
    auto it = obj->find(key);
    if (it == obj->end() || it->is_null()) return def;
    const std::string field = path + "." + key;
    if (!it->is_number()) {
      problems.push_back(field + " = " + Show(*it) + ": must be a number");
      return def;
    }
    const double x = it->get<double>();
    if (!std::isfinite(x)) {
      problems.push_back(field + " = " + Show(*it) + ": must be a finite number");
      return def;
    }
    if (given) *given = true;
    return x;
  }

  void Positive(const std::string& field, double x) {
    if (!(x > 0.0)) problems.push_back(field + " = " + Num(x) + ": must be > 0");
  }
  void NonNegative(const std::string& field, double x) {
    if (!(x >= 0.0)) problems.push_back(field + " = " + Num(x) + ": must be >= 0");
  }
  void Angle(const std::string& field, double deg) {
    if (!(std::abs(deg) < 90.0)) problems.push_back(field + " = " + Num(deg) + ": |angle| must be < 90 deg");
  }
  int SurfaceIndex(const json* obj, const char* key, const std::string& path, int def) {
    const size_t before = problems.size();
    const double x = Number(obj, key, path, def);
    if (problems.size() != before) return def;
    if (x != 1.0 && x != 2.0) {
      problems.push_back(path + "." + key + " = " + Num(x) + ": must be 1 or 2");
      return def;
    }
    return static_cast<int>(x);
  }
  // An enumerated string; returns the index into `allowed`, or `def` on absence or a problem.
  int Enum(const json* obj, const char* key, const std::string& path, std::initializer_list<const char*> allowed,
           int def) {
    if (!obj) return def;
    auto it = obj->find(key);
    if (it == obj->end() || it->is_null()) return def;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    const std::string field = path.empty() ? key : path + "." + key;
    if (!it->is_string()) {
      problems.push_back(field + " = " + Show(*it) + ": must be one of " + list);
      return def;
    }
    const std::string& s = it->get_ref<const std::string&>();
    int i = 0;
    for (const char* a : allowed) {
      if (s == a) return i;
      ++i;
    }
    problems.push_back(field + " = " + Show(*it) + ": must be one of " + list);
    return def;
  }

  static std::string Num(double x) {
    std::ostringstream os;
    os.precision(15);
    os << x;
    return os.str();
  }

 private:
  const ParseOptions& opt_;
};

}  // namespace

namespace {

// The document; empty, with the problem in *out, when the text is not JSON or not an object.
std::optional<json> ParseDocument(std::string_view text, ParsedConfig* out) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  } catch (const json::exception& e) {  // e.g. a number literal that overflows a double
    out->problems.push_back(std::string("malformed JSON: ") + e.what() + " (numbers must be finite)");
    return std::nullopt;
  }
  if (doc.is_discarded()) {
    // Locate the error for the message: parse again with exceptions (only on the failure path).
    std::string what = "malformed JSON";
    try {
      const json again = json::parse(text.begin(), text.end());
      (void)again;
    } catch (const json::parse_error& e) {
      what = std::string("malformed JSON: ") + e.what();
    }
    out->problems.push_back(what);
    return std::nullopt;
  }
  if (!doc.is_object()) {
    out->problems.push_back("configuration = " + Show(doc) + ": must be a JSON object");
    return std::nullopt;
  }
  return doc;
}

void ReadCase(Reader& rd, json& doc, ParsedConfig* out) {
  static constexpr std::initializer_list<const char*> kCases = {"front", "lateral", "right", "rear", "left",
                                                                "two_wheel"};
  auto case_it = doc.find("case");
  out->case_json = (case_it == doc.end() || case_it->is_null()) ? "\"front\"" : case_it->dump();
  const int case_index = rd.Enum(&doc, "case", "", kCases, 0);
  static constexpr ContactCase kCaseValues[] = {ContactCase::kFront, ContactCase::kRight, ContactCase::kRight,
                                                ContactCase::kRear,  ContactCase::kLeft,  ContactCase::kTwoWheel};
  out->input.contact_case = kCaseValues[case_index];
}

// The robot block (mm and N at the edge, defaults from the default robot) and its hard limits.
void ReadRobot(Reader& rd, json& doc, const RobotModel& dr, RobotModel* robot) {
  RobotModel& r = *robot;
  r = dr;
  if (const json* rb = rd.Block(doc, "robot", "robot")) {
    rd.CheckKeys(rb, "robot", {"W", "x_f", "x_r", "y_t", "a1", "d2c", "R_c", "cog"});
    bool any = false, g = false;
    r.weight_N = rd.Number(rb, "W", "robot", dr.weight_N, &g); any |= g;
    r.x_front_m = MmToM(rd.Number(rb, "x_f", "robot", MToMm(dr.x_front_m), &g)); any |= g;
    r.x_rear_m = MmToM(rd.Number(rb, "x_r", "robot", MToMm(dr.x_rear_m), &g)); any |= g;
    r.track_m = MmToM(rd.Number(rb, "y_t", "robot", MToMm(dr.track_m), &g)); any |= g;
    r.arm_a1_m = MmToM(rd.Number(rb, "a1", "robot", MToMm(dr.arm_a1_m), &g)); any |= g;
    r.arm_d2c_m = MmToM(rd.Number(rb, "d2c", "robot", MToMm(dr.arm_d2c_m), &g)); any |= g;
    r.wheel_radius_m = MmToM(rd.Number(rb, "R_c", "robot", MToMm(dr.wheel_radius_m), &g)); any |= g;
    if (const json* cb = rd.Block(*rb, "cog", "robot.cog")) {
      rd.CheckKeys(cb, "robot.cog", {"a", "b", "c", "d", "r"});
      r.cog.ka_m = MmToM(rd.Number(cb, "a", "robot.cog", MToMm(dr.cog.ka_m), &g)); any |= g;
      r.cog.kb_m = MmToM(rd.Number(cb, "b", "robot.cog", MToMm(dr.cog.kb_m), &g)); any |= g;
      r.cog.kc = rd.Number(cb, "c", "robot.cog", dr.cog.kc, &g); any |= g;
      r.cog.kd_m = MmToM(rd.Number(cb, "d", "robot.cog", MToMm(dr.cog.kd_m), &g)); any |= g;
      r.cog.kr_m = MmToM(rd.Number(cb, "r", "robot.cog", MToMm(dr.cog.kr_m), &g)); any |= g;
    }
    if (any) r.name = "json";
  }
  // Hard limits on the values as given (mm and N), §9.1. The JSON exchange format (§13) always
  // describes the paper's arm; a robot file may describe a robot without one, unless this
  // configuration gives the arm's reach.
  r.has_arm = dr.has_arm || (doc.contains("robot") && doc["robot"].is_object() && doc["robot"].contains("a1"));
  rd.Positive("robot.W", r.weight_N);
  rd.Positive("robot.x_f", MToMm(r.x_front_m));
  rd.Positive("robot.x_r", MToMm(r.x_rear_m));
  rd.Positive("robot.y_t", MToMm(r.track_m));
  if (r.has_arm) rd.Positive("robot.a1", MToMm(r.arm_a1_m));
  rd.NonNegative("robot.R_c", MToMm(r.wheel_radius_m));
}

// s1, s2: required, with a required mu_s.
void ReadSurfaces(Reader& rd, json& doc, SlipInput* in) {
  for (int s = 0; s < 2; ++s) {
    const char* key = s == 0 ? "s1" : "s2";
    const std::string path = key;
    const json* sb = rd.Block(doc, key, path);
    if (!sb) {
      auto it = doc.find(key);
      if (it == doc.end() || it->is_null()) rd.problems.push_back(path + ": missing (required, with mu_s)");
      continue;
    }
    rd.CheckKeys(sb, path, {"roll_deg", "pitch_deg", "mu_s"});
    const double roll_deg = rd.Number(sb, "roll_deg", path, 0.0);
    const double pitch_deg = rd.Number(sb, "pitch_deg", path, 0.0);
    rd.Angle(path + ".roll_deg", roll_deg);
    rd.Angle(path + ".pitch_deg", pitch_deg);
    bool given = false;
    const size_t before = rd.problems.size();
    const double mu = rd.Number(sb, "mu_s", path, 0.0, &given);
    if (!given && rd.problems.size() == before) rd.problems.push_back(path + ".mu_s: missing (required)");
    else if (given) rd.Positive(path + ".mu_s", mu);
    in->surfaces[s].attitude = {DegToRad(roll_deg), DegToRad(pitch_deg)};
    in->surfaces[s].mu_s = mu;
  }

}

// robot_pose, arm, ee.
void ReadPoseArmAndEndEffector(Reader& rd, json& doc, SlipInput* in) {
  const RobotModel& r = in->robot;
  const json* pb = rd.Block(doc, "robot_pose", "robot_pose");
  rd.CheckKeys(pb, "robot_pose", {"roll_deg", "pitch_deg"});
  const double rc_deg = rd.Number(pb, "roll_deg", "robot_pose", 0.0);
  const double pc_deg = rd.Number(pb, "pitch_deg", "robot_pose", 0.0);
  rd.Angle("robot_pose.roll_deg", rc_deg);
  rd.Angle("robot_pose.pitch_deg", pc_deg);
  in->robot_attitude = {DegToRad(rc_deg), DegToRad(pc_deg)};

  const json* ab = rd.Block(doc, "arm", "arm");
  rd.CheckKeys(ab, "arm", {"theta1_deg", "d2"});
  in->arm.theta1_rad = DegToRad(rd.Number(ab, "theta1_deg", "arm", 0.0));
  bool d2_given = false;
  const double d2_mm = rd.Number(ab, "d2", "arm", MToMm(r.arm_d2c_m), &d2_given);
  if (d2_given) in->arm.d2_m = MmToM(d2_mm);

  const json* eb = rd.Block(doc, "ee", "ee");
  rd.CheckKeys(eb, "ee", {"Fs", "surface"});
  in->ee.force_N = rd.Number(eb, "Fs", "ee", 0.0);
  rd.NonNegative("ee.Fs", in->ee.force_N);
  in->ee.surface = rd.SurfaceIndex(eb, "surface", "ee", 1);

}

// two_wheel: read and validated only for case two_wheel.
void ReadTwoWheel(Reader& rd, json& doc, SlipInput* in) {
  if (in->contact_case != ContactCase::kTwoWheel) return;
  const json* tb = rd.Block(doc, "two_wheel", "two_wheel");
  rd.CheckKeys(tb, "two_wheel", {"support", "surface"});
  static constexpr SupportPair kPairs[] = {SupportPair::kRear, SupportPair::kFront, SupportPair::kRight,
                                           SupportPair::kLeft};
  in->two_wheel.pair = kPairs[rd.Enum(tb, "support", "two_wheel", {"rear", "front", "right", "left"}, 0)];
  in->two_wheel.surface = rd.SurfaceIndex(tb, "surface", "two_wheel", 1);
}

void ReadModelOptions(Reader& rd, json& doc, SlipInput* in) {
  const json* ob = rd.Block(doc, "options", "options");
  rd.CheckKeys(ob, "options",
               {"horizontal_tol_deg", "rule4", "combine", "delta", "delta_override_deg", "literal_signs"});
  const double tol_deg = rd.Number(ob, "horizontal_tol_deg", "options", 1.0);
  rd.NonNegative("options.horizontal_tol_deg", tol_deg);
  in->options.horizontal_tol_rad = DegToRad(tol_deg);
  in->options.rule4 = rd.Enum(ob, "rule4", "options", {"conditional", "always"}, 0) == 0 ? Rule4Mode::kConditional
                                                                                        : Rule4Mode::kAlways;
  in->options.combine =
      rd.Enum(ob, "combine", "options", {"sum", "load"}, 0) == 0 ? CombineMode::kSum : CombineMode::kLoad;
  // slipnav's extension (docs/mechanics-model.md): δ from the rules (the paper) or from mechanics.
  in->options.delta_model = rd.Enum(ob, "delta", "options", {"rules", "mechanics"}, 0) == 0 ? DeltaModel::kRules
                                                                                          : DeltaModel::kMechanics;
  if (ob) {
    auto it = ob->find("delta_override_deg");
    if (it != ob->end() && !it->is_null()) {
      bool good = it->is_array() && it->size() == 2;
      if (good)
        for (const json& v : *it) good = good && v.is_number() && std::isfinite(v.get<double>());
      if (!good) {
        rd.problems.push_back("options.delta_override_deg = " + Show(*it) +
                              ": must be null or an array of two finite numbers [delta1, delta2] in degrees");
      } else {
        in->options.delta_override_rad =
            std::array<double, 2>{DegToRad((*it)[0].get<double>()), DegToRad((*it)[1].get<double>())};
      }
    }
    auto ls = ob->find("literal_signs");
    if (ls != ob->end() && !ls->is_null()) {
      if (!ls->is_boolean()) {
        rd.problems.push_back("options.literal_signs = " + Show(*ls) + ": must be true or false");
      } else {
        in->options.literal_signs = ls->get<bool>();
      }
    }
  }
}

}  // namespace

ParsedConfig ParseConfig(std::string_view text, const ParseOptions& options) {
  ParsedConfig out;
  std::optional<json> parsed = ParseDocument(text, &out);
  if (!parsed) return out;
  json& doc = *parsed;
  Reader rd(options);
  rd.CheckKeys(&doc, "", {"case", "robot", "s1", "s2", "robot_pose", "arm", "ee", "two_wheel", "options"});
  ReadCase(rd, doc, &out);
  ReadRobot(rd, doc, options.default_robot, &out.input.robot);
  ReadSurfaces(rd, doc, &out.input);
  ReadPoseArmAndEndEffector(rd, doc, &out.input);
  ReadTwoWheel(rd, doc, &out.input);
  ReadModelOptions(rd, doc, &out.input);
  out.problems = std::move(rd.problems);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Result → JSON

namespace {

using ojson = nlohmann::ordered_json;

ojson Opt(const std::optional<double>& x, double factor = 1.0) {
  return (x && std::isfinite(*x)) ? ojson(*x * factor) : ojson(nullptr);
}
ojson Deg(const std::optional<double>& x) { return x ? ojson(RadToDeg(*x)) : ojson(nullptr); }
ojson Vec(const Eigen::Vector3d& v, double factor = 1.0) {
  return ojson::array({v.x() * factor, v.y() * factor, v.z() * factor});
}
ojson OptVec(const std::optional<Eigen::Vector3d>& v, double factor = 1.0) {
  return v ? Vec(*v, factor) : ojson(nullptr);
}

ojson Flags(const SlipResult& r) {
  ojson f = ojson::array();
  if (r.friction_reversed) f.push_back("friction_reversed");
  if (r.beyond_limit) f.push_back("beyond_limit");
  return f;
}

ojson Primary(const SlipResult* r, const std::vector<std::string>& problems, std::string_view case_json) {
  ojson j = ojson::object();
  j["case"] = ojson::parse(case_json.begin(), case_json.end(), nullptr, false);
  if (j["case"].is_discarded()) j["case"] = nullptr;
  j["status"] = r ? std::string(ToString(r->status)) : "invalid_input";
  j["flags"] = r ? Flags(*r) : ojson::array();
  j["problems"] = problems;
  if (!r || r->status == SlipStatus::kInvalidInput) {
    for (const char* k : {"delta_rule", "delta1_deg", "delta2_deg", "F5", "F5_c", "mu1", "mu2", "N_s1", "N_s2",
                          "N_s1_lim", "N_s2_lim", "Is1_raw", "Is2_raw", "Is1", "Is2", "Isg"})
      j[k] = nullptr;
    return j;
  }
  j["delta_rule"] = r->delta_rule ? ojson(std::string(ToString(*r->delta_rule))) : ojson(nullptr);
  j["delta1_deg"] = Deg(r->delta1_rad);
  j["delta2_deg"] = Deg(r->delta2_rad);
  j["F5"] = Opt(r->F5_N);
  j["F5_c"] = OptVec(r->F5_C);
  j["mu1"] = Opt(r->mu1);
  j["mu2"] = Opt(r->mu2);
  j["N_s1"] = Opt(r->N_s1);
  j["N_s2"] = Opt(r->N_s2);
  j["N_s1_lim"] = Opt(r->N_s1_lim);
  j["N_s2_lim"] = Opt(r->N_s2_lim);
  j["Is1_raw"] = Opt(r->Is1_raw);
  j["Is2_raw"] = Opt(r->Is2_raw);
  j["Is1"] = Opt(r->Is1);
  j["Is2"] = Opt(r->Is2);
  j["Isg"] = Opt(r->Isg);
  return j;
}

ojson DeltaDiagJson(const DeltaDiagnostics& g) {
  ojson dd = ojson::object();
  dd["theta1_deg"] = RadToDeg(g.theta1_rad);
  dd["theta2_deg"] = RadToDeg(g.theta2_rad);
  dd["beta1_deg"] = RadToDeg(g.beta1_rad);
  dd["beta2_deg"] = RadToDeg(g.beta2_rad);
  dd["eps1_deg"] = RadToDeg(g.eps1_rad);
  dd["eps2_deg"] = RadToDeg(g.eps2_rad);
  dd["dbeta_deg"] = Deg(g.dbeta_rad);
  dd["concavity"] = Opt(g.concavity);
  dd["slides_toward"] = g.slides_toward ? ojson(*g.slides_toward) : ojson(nullptr);
  dd["shape"] = g.concave ? ojson(*g.concave ? "concave" : "convex") : ojson(nullptr);
  return dd;
}

ojson QuadraticJson(const QuadraticDiagnostics& q) {
  constexpr double kMm = 1000.0;
  static constexpr const char* kKinds[] = {"quadratic", "linear", "degenerate", "complex"};
  ojson roots = ojson::array(), adm = ojson::array();
  for (int i = 0; i < q.root_count; ++i) roots.push_back(q.roots[i]);
  for (int i = 0; i < q.admissible_count; ++i) adm.push_back(q.admissible[i]);
  return {{"A", q.A * kMm}, {"B", q.B * kMm}, {"C", q.C * kMm}, {"kind", kKinds[static_cast<int>(q.kind)]},
          {"roots", roots}, {"admissible", adm}, {"chosen", Opt(q.chosen)}};
}

ojson MechanicsJson(const MechanicsDiagnostics& md) {
  auto vec = [](const Eigen::Vector3d& v) { return ojson::array({v.x(), v.y(), v.z()}); };
  ojson wheels = ojson::array();
  for (int k = 0; k < 4; ++k)
    wheels.push_back({{"force_c", vec(md.wheel_force_C[k])}, {"normal", md.wheel_normal_N[k]},
                      {"fraction", md.wheel_fraction[k]}});
  return {{"rho", md.rho},
          {"rho_s1", md.rho_surface[0]},
          {"rho_s2", md.rho_surface[1]},
          {"F_s1_c", vec(md.F_s1_C)},
          {"F_s2_c", vec(md.F_s2_C)},
          {"wheels", wheels},
          {"iterations", md.iterations}};
}

void FourWheelDiag(const FourWheelDiagnostics& d, ojson* j) {
  constexpr double kMm = 1000.0;  // lengths and moments to mm, N·mm
  (*j)["W_c"] = Vec(d.W_c);
  (*j)["cog"] = Vec(d.cog_C, kMm);
  (*j)["ee_pos"] = Vec(d.ee_C, kMm);
  (*j)["p"] = d.p * kMm;
  (*j)["q"] = d.q * kMm;
  (*j)["m"] = d.m;
  (*j)["n"] = d.n;
  (*j)["o"] = d.o;
  (*j)["load_z_s2"] = d.load_z_s2;
  (*j)["load_z_s1"] = d.load_z_s1;
  (*j)["dx_s2_pair"] = Opt(d.dx_s2_pair, kMm);
  (*j)["dx_s1_pair"] = Opt(d.dx_s1_pair, kMm);
  (*j)["delta_diag"] = d.delta ? DeltaDiagJson(*d.delta) : ojson(nullptr);
  ojson lift = ojson::array();
  if (d.lift_s2_pair) lift.push_back("s2_pair");
  if (d.lift_s1_pair) lift.push_back("s1_pair");
  (*j)["lift_off"] = (d.lift_s2_pair || d.lift_s1_pair) ? lift : ojson(nullptr);
  (*j)["combine_weights"] =
      d.combine_weights ? ojson::array({(*d.combine_weights)[0], (*d.combine_weights)[1]}) : ojson(nullptr);
  if (d.process) {
    const ProcessVariables& p = *d.process;
    (*j)["process"] = {{"a", p.a}, {"b", p.b}, {"c", p.c}, {"d", p.d}, {"e", p.e}, {"f", p.f},
                       {"g", p.g}, {"h", p.h}, {"i", p.i}, {"j", p.j}, {"k", p.k}, {"l", p.l},
                       {"r", p.r * kMm}, {"s", p.s * kMm}, {"t", p.t * kMm}, {"v", p.v * kMm}};
  } else {
    (*j)["process"] = nullptr;
  }
  (*j)["quadratic"] = d.quadratic ? QuadraticJson(*d.quadratic) : ojson(nullptr);
  (*j)["limit_den"] =
      d.limit_den ? ojson{{"s1", (*d.limit_den)[0]}, {"s2", (*d.limit_den)[1]}} : ojson(nullptr);
  if (d.residuals) {
    (*j)["residual_x"] = (*d.residuals)[0];
    (*j)["residual_y"] = (*d.residuals)[1];
    (*j)["residual_z"] = (*d.residuals)[2];
    (*j)["residual_M"] = (*d.residuals)[3] * kMm;
  } else {
    for (const char* k : {"residual_x", "residual_y", "residual_z", "residual_M"}) (*j)[k] = nullptr;
  }
  // slipnav's extension: the mechanics model's solution (options.delta = "mechanics"), else null.
  (*j)["mechanics"] = d.mechanics ? MechanicsJson(*d.mechanics) : ojson(nullptr);
}

void TwoWheelDiag(const TwoWheelDiagnostics& d, ojson* j) {
  constexpr double kMm = 1000.0;
  (*j)["support"] = std::string(ToString(d.support));
  (*j)["support_surface"] = d.support_surface;
  (*j)["W_c"] = Vec(d.W_c);
  (*j)["cog"] = Vec(d.cog_C, kMm);
  (*j)["ee_pos"] = Vec(d.ee_C, kMm);
  (*j)["dx_pair"] = Opt(d.dx_pair, kMm);
  (*j)["F5_num"] = std::isfinite(d.F5_num) ? ojson(d.F5_num * kMm) : ojson(nullptr);
  (*j)["F5_den"] = std::isfinite(d.F5_den) ? ojson(d.F5_den * kMm) : ojson(nullptr);
  (*j)["F_pair_c"] = OptVec(d.F_pair_C);
  (*j)["F_pair_s"] = OptVec(d.F_pair_S);
}

std::string Dump(const ojson& j, bool pretty) {
  return j.dump(pretty ? 2 : -1, ' ', false, ojson::error_handler_t::replace);
}

}  // namespace

std::string ResultToJson(const SlipResult& r, std::string_view case_json, bool pretty) {
  ojson j = Primary(&r, r.problems, case_json);
  if (r.status != SlipStatus::kInvalidInput) {
    if (r.four_wheel) FourWheelDiag(*r.four_wheel, &j);
    if (r.two_wheel) TwoWheelDiag(*r.two_wheel, &j);
  }
  return Dump(j, pretty);
}

std::string InvalidResultJson(const std::vector<std::string>& problems, std::string_view case_json, bool pretty) {
  return Dump(Primary(nullptr, problems, case_json), pretty);
}

std::string ScoreJson(std::string_view text, const ParseOptions& options, bool* valid, bool pretty) {
  try {
    const ParsedConfig cfg = ParseConfig(text, options);
    if (!cfg.problems.empty()) {
      if (valid) *valid = false;
      return InvalidResultJson(cfg.problems, cfg.case_json, pretty);
    }
    SlipInput in = cfg.input;
    if (options.model == ParseOptions::Model::kPaper) in.options.delta_model = DeltaModel::kRules;
    if (options.model == ParseOptions::Model::kMechanics) in.options.delta_model = DeltaModel::kMechanics;
    const SlipResult r =
        options.model == ParseOptions::Model::kContactSet ? EvaluateSlipByContactSet(in) : EvaluateSlip(in);
    if (valid) *valid = r.status != SlipStatus::kInvalidInput;
    return ResultToJson(r, cfg.case_json, pretty);
  } catch (const std::exception& e) {  // e.g. std::bad_alloc: still one result per line
    if (valid) *valid = false;
    return InvalidResultJson({std::string("internal error: ") + e.what()}, "null", pretty);
  }
}

std::string ConfigToJson(const SlipInput& in) {
  const RobotModel& r = in.robot;
  static constexpr const char* kSupport[] = {"rear", "front", "right", "left"};
  ojson j = {
      {"case", std::string(ToString(in.contact_case))},
      {"robot",
       {{"W", r.weight_N}, {"x_f", MToMm(r.x_front_m)}, {"x_r", MToMm(r.x_rear_m)}, {"y_t", MToMm(r.track_m)},
        {"a1", MToMm(r.arm_a1_m)}, {"d2c", MToMm(r.arm_d2c_m)}, {"R_c", MToMm(r.wheel_radius_m)},
        {"cog",
         {{"a", MToMm(r.cog.ka_m)}, {"b", MToMm(r.cog.kb_m)}, {"c", r.cog.kc}, {"d", MToMm(r.cog.kd_m)},
          {"r", MToMm(r.cog.kr_m)}}}}},
      {"s1", {{"roll_deg", RadToDeg(in.surfaces[0].attitude.roll_rad)},
              {"pitch_deg", RadToDeg(in.surfaces[0].attitude.pitch_rad)}, {"mu_s", in.surfaces[0].mu_s}}},
      {"s2", {{"roll_deg", RadToDeg(in.surfaces[1].attitude.roll_rad)},
              {"pitch_deg", RadToDeg(in.surfaces[1].attitude.pitch_rad)}, {"mu_s", in.surfaces[1].mu_s}}},
      {"robot_pose", {{"roll_deg", RadToDeg(in.robot_attitude.roll_rad)},
                      {"pitch_deg", RadToDeg(in.robot_attitude.pitch_rad)}}},
      {"arm", {{"theta1_deg", RadToDeg(in.arm.theta1_rad)},
               {"d2", MToMm(in.arm.d2_m.value_or(r.arm_d2c_m))}}},
      {"ee", {{"Fs", in.ee.force_N}, {"surface", in.ee.surface}}},
      {"two_wheel", {{"support", kSupport[static_cast<int>(in.two_wheel.pair)]}, {"surface", in.two_wheel.surface}}},
      {"options",
       {{"horizontal_tol_deg", RadToDeg(in.options.horizontal_tol_rad)},
        {"rule4", in.options.rule4 == Rule4Mode::kConditional ? "conditional" : "always"},
        {"combine", in.options.combine == CombineMode::kSum ? "sum" : "load"},
        {"delta", in.options.delta_model == DeltaModel::kRules ? "rules" : "mechanics"},
        {"delta_override_deg",
         in.options.delta_override_rad
             ? ojson::array({RadToDeg((*in.options.delta_override_rad)[0]), RadToDeg((*in.options.delta_override_rad)[1])})
             : ojson(nullptr)},
        {"literal_signs", in.options.literal_signs}}}};
  return j.dump();
}

}  // namespace slipnav::slip::io
