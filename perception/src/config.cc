// The perception configuration: one YAML file, every key optional, unknown keys refused.

#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "slipnav/perception/pipeline.h"
#include "slipnav/common/read_file.h"
#include "slipnav/common/errors.h"
#include "slipnav/slip/conventions.h"

namespace slipnav::perception {
namespace {

enum class Kind { kDouble, kDeg, kInt, kVec3, kGravity };

struct Entry {
  const char* section;
  const char* key;
  Kind kind;
  void* field;
};

std::vector<Entry> Table(PerceptionConfig& c) {
  return {{"gravity", "up", Kind::kGravity, &c.gravity},
          {"gravity", "auto_max_tilt_deg", Kind::kDeg, &c.gravity.auto_max_tilt_rad},
          {"crop", "min_m", Kind::kVec3, &c.crop_min},
          {"crop", "max_m", Kind::kVec3, &c.crop_max},
          {"crop", "max_range_m", Kind::kDouble, &c.max_range_m},
          {"voxel", "size_m", Kind::kDouble, &c.voxel_m},
          {"voxel", "min_points", Kind::kInt, &c.min_points_per_voxel},
          {"voxel", "max_size_m", Kind::kDouble, &c.max_voxel_m},
          {"voxel", "coarsen_outlier_fraction", Kind::kDouble, &c.coarsen_outlier_fraction},
          {"neighbourhood", "radius_m", Kind::kDouble, &c.neighbour_radius_m},
          {"neighbourhood", "outlier_min_neighbours", Kind::kInt, &c.outlier_min_neighbours},
          {"growing", "angle_deg", Kind::kDeg, &c.grow_angle_rad},
          {"growing", "distance_m", Kind::kDouble, &c.grow_distance_m},
          {"growing", "seed_max_curvature", Kind::kDouble, &c.seed_max_curvature},
          {"growing", "grow_max_curvature", Kind::kDouble, &c.grow_max_curvature},
          {"refine", "iterations", Kind::kInt, &c.refine_iterations},
          {"refine", "assign_rms_m", Kind::kDouble, &c.assign_rms_m},
          {"merge", "angle_deg", Kind::kDeg, &c.merge_angle_rad},
          {"merge", "distance_m", Kind::kDouble, &c.merge_distance_m},
          {"surfaces", "min_area_m2", Kind::kDouble, &c.min_area_m2},
          {"surfaces", "obstacle_slope_deg", Kind::kDeg, &c.obstacle_slope_rad},
          {"surfaces", "thin_obstacle_min_voxels", Kind::kInt, &c.thin_obstacle_min_voxels},
          {"surfaces", "vertical_snap_deg", Kind::kDeg, &c.vertical_snap_rad},
          {"surfaces", "rough_max_rms_m", Kind::kDouble, &c.rough_max_rms_m},
          {"surfaces", "rough_min_voxels", Kind::kInt, &c.rough_min_voxels},
          {"scan_gaps", "per_range", Kind::kDouble, &c.scan_gap_per_range},
          {"scan_gaps", "max_m", Kind::kDouble, &c.scan_gap_max_m},
          {"scan_gaps", "crease_max_deg", Kind::kDeg, &c.scan_gap_crease_max_rad},
          {"scan_gaps", "ramp_max_deg", Kind::kDeg, &c.scan_gap_ramp_max_rad},
          {"scan_gaps", "ramp_min_rays", Kind::kInt, &c.scan_gap_ramp_min_rays},
          {"boundary", "simplify_m", Kind::kDouble, &c.boundary_simplify_m},
          {"boundary", "close_cells", Kind::kInt, &c.boundary_close_cells},
          {"edges", "min_support", Kind::kInt, &c.min_edge_support},
          {"edges", "step_min_height_m", Kind::kDouble, &c.step_min_height_m},
          {"edges", "min_length_m", Kind::kDouble, &c.min_edge_length_m},
          {"friction", "default_mu_s", Kind::kDouble, &c.default_mu_s},
          {"octomap", "resolution_m", Kind::kDouble, &c.octomap_resolution_m},
          {"octomap", "min_height_m", Kind::kDouble, &c.octomap_min_height_m},
          {"index", "resolution_m", Kind::kDouble, &c.index_resolution_m},
          {"compute", "threads", Kind::kInt, &c.threads}};
}

std::string GravityText(const Gravity& g) {
  std::ostringstream os;
  os.precision(17);
  switch (g.mode) {
    case Gravity::Mode::kNone: return "none";
    case Gravity::Mode::kAuto: return "auto";
    case Gravity::Mode::kUp: os << g.up.x() << "," << g.up.y() << "," << g.up.z(); return os.str();
    case Gravity::Mode::kRotation:
      os << "quat:" << g.rotation.w() << "," << g.rotation.x() << "," << g.rotation.y() << "," << g.rotation.z();
      return os.str();
  }
  return "none";
}

std::vector<double> Numbers(std::string_view text, std::string_view what) {
  std::vector<double> v;
  std::string s(text);
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    try {
      std::size_t used = 0;
      const double x = std::stod(tok, &used);
      if (used != tok.size() || !std::isfinite(x)) throw std::invalid_argument("");
      v.push_back(x);
    } catch (const std::exception&) {
      throw std::invalid_argument(std::string(what) + ": '" + tok + "' is not a number");
    }
  }
  return v;
}

}  // namespace

Gravity ParseGravity(std::string_view text) {
  Gravity g;
  const std::string what = "gravity '" + std::string(text) + "'";
  if (text == "none" || text.empty()) return g;
  if (text == "auto") {
    g.mode = Gravity::Mode::kAuto;
    return g;
  }
  if (text.rfind("rpy:", 0) == 0) {
    const auto v = Numbers(text.substr(4), what);
    if (v.size() != 3) throw std::invalid_argument(what + ": rpy needs 3 angles in degrees");
    g.mode = Gravity::Mode::kRotation;
    g.rotation = Eigen::AngleAxisd(slip::DegToRad(v[2]), Eigen::Vector3d::UnitZ()) *
                 Eigen::AngleAxisd(slip::DegToRad(v[1]), Eigen::Vector3d::UnitY()) *
                 Eigen::AngleAxisd(slip::DegToRad(v[0]), Eigen::Vector3d::UnitX());
    return g;
  }
  if (text.rfind("quat:", 0) == 0) {
    const auto v = Numbers(text.substr(5), what);
    if (v.size() != 4) throw std::invalid_argument(what + ": quat needs w,x,y,z");
    Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
    if (q.norm() < 1e-9) throw std::invalid_argument(what + ": zero quaternion");
    g.mode = Gravity::Mode::kRotation;
    g.rotation = q.normalized();
    return g;
  }
  const auto v = Numbers(text, what);
  if (v.size() != 3) throw std::invalid_argument(what + ": use none, auto, x,y,z, rpy:r,p,y (deg) or quat:w,x,y,z");
  Eigen::Vector3d up(v[0], v[1], v[2]);
  if (up.norm() < 1e-9) throw std::invalid_argument(what + ": zero up vector");
  g.mode = Gravity::Mode::kUp;
  g.up = up.normalized();
  return g;
}

bool CanCoarsen(const PerceptionConfig& config) { return 2.0 * config.voxel_m <= config.max_voxel_m + 1e-12; }

PerceptionConfig CoarsenedOnce(const PerceptionConfig& config) {
  PerceptionConfig c = config;
  c.voxel_m *= 2.0;
  c.neighbour_radius_m *= 2.0;
  // The boundary tolerance stays: it is how far a boundary may stray from the traced cells, which
  // is what a wheel near it sees, whatever the voxel (doubled with it, it cut 16 cm into a scan's
  // 0.2 m-voxel surfaces).
  return c;
}

PerceptionConfig CoarsenedTo(const PerceptionConfig& config, double voxel_m) {
  PerceptionConfig c = config;
  // The same doublings as the pipeline's, so that every value is the one it computes.
  while (c.voxel_m < voxel_m * (1.0 - 1e-9) && CanCoarsen(c)) c = CoarsenedOnce(c);
  if (!(std::abs(c.voxel_m - voxel_m) <= 1e-9 * voxel_m))
    throw std::invalid_argument("voxel " + std::to_string(voxel_m) + " m: not a coarsening of the " +
                                std::to_string(config.voxel_m) + " m voxel up to " + std::to_string(config.max_voxel_m) + " m");
  return c;
}

void ValidatePerceptionConfig(const PerceptionConfig& c) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("perception config: ") + name + " = " + std::to_string(v) + ": must be > 0");
  };
  positive(c.voxel_m, "voxel.size_m");
  positive(c.neighbour_radius_m, "neighbourhood.radius_m");
  positive(c.grow_angle_rad, "growing.angle_deg");
  positive(c.grow_distance_m, "growing.distance_m");
  positive(c.assign_rms_m, "refine.assign_rms_m");
  positive(c.octomap_resolution_m, "octomap.resolution_m");
  positive(c.index_resolution_m, "index.resolution_m");
  positive(c.default_mu_s, "friction.default_mu_s");
  positive(c.max_range_m, "crop.max_range_m");
  if (c.voxel_m < 0.005)
    throw std::invalid_argument("perception config: voxel.size_m = " + std::to_string(c.voxel_m) + ": below 5 mm");
  if (c.neighbour_radius_m < c.voxel_m)
    throw std::invalid_argument("perception config: neighbourhood.radius_m must be at least voxel.size_m");
  if (c.neighbour_radius_m > 6.0 * c.voxel_m)
    throw std::invalid_argument("perception config: neighbourhood.radius_m above 6 voxels (too slow); use larger voxels");
  if (!(c.vertical_snap_rad >= 0.0) || !(c.vertical_snap_rad < 0.5))
    throw std::invalid_argument("perception config: surfaces.vertical_snap_deg must be in [0, 28.6)");
  if (c.thin_obstacle_min_voxels < 0)
    throw std::invalid_argument("perception config: surfaces.thin_obstacle_min_voxels must be >= 0");
  if (c.boundary_close_cells < 0 || c.boundary_close_cells > 10)
    throw std::invalid_argument("perception config: boundary.close_cells must be in [0, 10]");
  if (c.refine_iterations < 0 || c.refine_iterations > 20)
    throw std::invalid_argument("perception config: refine.iterations must be in [0, 20]");
  if (!(c.obstacle_slope_rad > 0.0 && c.obstacle_slope_rad < slip::kPi / 2))
    throw std::invalid_argument("perception config: surfaces.obstacle_slope_deg must be in (0, 90)");
  if (!(c.rough_max_rms_m >= 0.0 && c.rough_max_rms_m <= 0.5))
    throw std::invalid_argument("perception config: surfaces.rough_max_rms_m must be in [0, 0.5]");
  if (c.rough_min_voxels < 3)
    throw std::invalid_argument("perception config: surfaces.rough_min_voxels must be >= 3");
  if (!(c.scan_gap_per_range >= 0.0 && c.scan_gap_per_range <= 1.0))
    throw std::invalid_argument("perception config: scan_gaps.per_range must be in [0, 1]");
  positive(c.scan_gap_max_m, "scan_gaps.max_m");
  if (!(c.scan_gap_crease_max_rad >= 0.0 && c.scan_gap_crease_max_rad <= slip::DegToRad(30.0)))
    throw std::invalid_argument("perception config: scan_gaps.crease_max_deg must be in [0, 30]");
  if (!(c.scan_gap_ramp_max_rad >= 0.0 && c.scan_gap_ramp_max_rad <= slip::DegToRad(30.0)))
    throw std::invalid_argument("perception config: scan_gaps.ramp_max_deg must be in [0, 30]");
  if (c.scan_gap_ramp_min_rays < 2 || c.scan_gap_ramp_min_rays > 1000)
    throw std::invalid_argument("perception config: scan_gaps.ramp_min_rays must be in [2, 1000]");
  if (c.threads < 0 || c.threads > 1024)
    throw std::invalid_argument("perception config: compute.threads = " + std::to_string(c.threads) +
                                ": must be in [0, 1024] (0: one per core)");
  if ((c.crop_min.array() >= c.crop_max.array()).any())
    throw std::invalid_argument("perception config: crop.min_m must be below crop.max_m on every axis");
}

PerceptionConfig PerceptionConfigFromYaml(std::string_view yaml, std::string_view source_view) {
  const std::string source(source_view);
  PerceptionConfig c;
  YAML::Node doc;
  try {
    doc = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw DataError(source + ": not valid YAML: " + e.what());
  }
  if (doc.IsNull()) return c;
  if (!doc.IsMap()) throw DataError(source + ": the top level must be a map of sections");
  auto table = Table(c);
  std::set<std::string> sections;
  for (const auto& e : table) sections.insert(e.section);
  for (const auto& kv : doc) {
    const std::string sec = kv.first.as<std::string>();
    if (sec == "format") {
      if (kv.second.as<std::string>() != "slipnav-perception/1")
        throw DataError(source + ": format '" + kv.second.as<std::string>() + "': expected slipnav-perception/1");
      continue;
    }
    if (!sections.count(sec)) throw DataError(source + ": unknown section '" + sec + "'");
    if (!kv.second.IsMap()) throw DataError(source + ": section '" + sec + "' must be a map");
    for (const auto& item : kv.second) {
      const std::string key = item.first.as<std::string>();
      const std::string where = source + ": " + sec + "." + key;
      const Entry* e = nullptr;
      for (const auto& t : table)
        if (sec == t.section && key == t.key) e = &t;
      if (!e) throw DataError(source + ": unknown key '" + sec + "." + key + "'");
      try {
        switch (e->kind) {
          case Kind::kDouble: {
            const double v = item.second.as<double>();
            if (!std::isfinite(v)) throw DataError("");
            *static_cast<double*>(e->field) = v;
            break;
          }
          case Kind::kDeg: {
            const double v = item.second.as<double>();
            if (!std::isfinite(v)) throw DataError("");
            *static_cast<double*>(e->field) = slip::DegToRad(v);
            break;
          }
          case Kind::kInt: *static_cast<int*>(e->field) = item.second.as<int>(); break;
          case Kind::kVec3: {
            const auto v = item.second.as<std::vector<double>>();
            if (v.size() != 3) throw DataError("");
            *static_cast<Eigen::Vector3d*>(e->field) = Eigen::Vector3d(v[0], v[1], v[2]);
            break;
          }
          case Kind::kGravity: {
            const double tilt = c.gravity.auto_max_tilt_rad;
            c.gravity = ParseGravity(item.second.as<std::string>());
            c.gravity.auto_max_tilt_rad = tilt;
            break;
          }
        }
      } catch (const std::invalid_argument& ex) {
        throw DataError(where + ": " + ex.what());
      } catch (const std::exception&) {
        throw DataError(where + ": bad value (expected " +
                                 std::string(e->kind == Kind::kVec3 ? "a list of 3 numbers" :
                                             e->kind == Kind::kInt ? "an integer" :
                                             e->kind == Kind::kGravity ? "a string" : "a number") + ")");
      }
    }
  }
  try {
    ValidatePerceptionConfig(c);
  } catch (const std::invalid_argument& ex) {
    throw DataError(source + ": " + ex.what());
  }
  return c;
}

PerceptionConfig LoadPerceptionConfig(const std::string& path) {
  return PerceptionConfigFromYaml(ReadFileToString(path, "the perception config"), path);
}

std::string PerceptionConfigToYaml(const PerceptionConfig& config) {
  PerceptionConfig c = config;
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "slipnav-perception/1";
  const auto table = Table(c);
  std::string current;
  for (const auto& e : table) {
    if (current != e.section) {
      if (!current.empty()) out << YAML::EndMap;
      current = e.section;
      out << YAML::Key << e.section << YAML::Value << YAML::BeginMap;
    }
    out << YAML::Key << e.key << YAML::Value;
    switch (e.kind) {
      case Kind::kDouble: out << *static_cast<double*>(e.field); break;
      case Kind::kDeg: out << slip::RadToDeg(*static_cast<double*>(e.field)); break;
      case Kind::kInt: out << *static_cast<int*>(e.field); break;
      case Kind::kVec3: {
        const auto& v = *static_cast<Eigen::Vector3d*>(e.field);
        out << YAML::Flow << std::vector<double>{v.x(), v.y(), v.z()};
        break;
      }
      case Kind::kGravity: out << GravityText(c.gravity); break;
    }
  }
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace slipnav::perception
