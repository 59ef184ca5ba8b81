// slipnav-terrain/1 and slipnav-friction/1 (JSON).

#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/common/read_file.h"
#include "slipnav/common/errors.h"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace slipnav::maps::io {
namespace {

using nlohmann::ordered_json;
using json = nlohmann::json;

// Version 2 adds the frame's origin; a map without one is written as version 1, as before.
constexpr const char* kTerrainFormat = "slipnav-terrain/1";
constexpr const char* kTerrainFormatWithOrigin = "slipnav-terrain/2";
constexpr const char* kFrictionFormat = "slipnav-friction/1";

ordered_json Vec(const Eigen::Vector3d& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

const char* ShapeName(EdgeShape s) {
  switch (s) {
    case EdgeShape::kConvex: return "convex";
    case EdgeShape::kConcave: return "concave";
    case EdgeShape::kStep: return "step";
  }
  return "convex";
}

// Reading with messages that name the source and the field.
class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw DataError(source_ + ": " + field + ": " + what);
  }
  void Keys(const json& obj, const std::string& path, const std::set<std::string>& allowed) const {
    if (!obj.is_object()) Fail(path.empty() ? "document" : path, "must be an object");
    for (auto it = obj.begin(); it != obj.end(); ++it)
      if (!allowed.count(it.key())) Fail((path.empty() ? "" : path + ".") + it.key(), "unknown key");
  }
  const json& At(const json& obj, const std::string& path, const char* key) const {
    auto it = obj.find(key);
    if (it == obj.end()) Fail(path + key, "missing");
    return *it;
  }
  double Number(const json& v, const std::string& field) const {
    if (!v.is_number()) Fail(field, v.dump() + " is not a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(field, "must be finite");
    return x;
  }
  Eigen::Vector3d Vec3(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 3) Fail(field, "must be an array of 3 numbers");
    return {Number(v[0], field + "[0]"), Number(v[1], field + "[1]"), Number(v[2], field + "[2]")};
  }
  Eigen::Vector2d Vec2(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 2) Fail(field, "must be an array of 2 numbers");
    return {Number(v[0], field + "[0]"), Number(v[1], field + "[1]")};
  }
  std::int64_t Integer(const json& v, const std::string& field) const {
    if (!v.is_number_integer()) Fail(field, v.dump() + " is not an integer");
    return v.get<std::int64_t>();
  }
  void Format(const json& doc, const char* expected) const {
    const json& f = At(doc, "", "format");
    if (!f.is_string() || f.get<std::string>() != expected)
      Fail("format", f.dump() + ": expected \"" + expected + "\"");
  }
  /// The format's version among `versions` (1-based index into them).
  int FormatOf(const json& doc, std::initializer_list<const char*> versions) const {
    const json& f = At(doc, "", "format");
    int k = 1;
    for (const char* v : versions) {
      if (f.is_string() && f.get<std::string>() == v) return k;
      ++k;
    }
    std::string known;
    for (const char* v : versions) known += (known.empty() ? "\"" : " or \"") + std::string(v) + "\"";
    Fail("format", f.dump() + ": expected " + known);
    return 0;
  }

 private:
  std::string source_;
};

json Parse(std::string_view text, std::string_view source) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    throw DataError(std::string(source) + ": malformed JSON: " + e.what());
  }
}

std::string WriteTerrainJson(const IndexOptions& index, const Eigen::Vector3d& frame_origin_m,
                             const std::vector<PlanarSurface>& map_surfaces, const std::vector<Edge>& map_edges,
                             const std::vector<SurfacePair>& map_pairs) {
  ordered_json doc;
  const bool shifted = !frame_origin_m.isZero(0.0);
  doc["format"] = shifted ? kTerrainFormatWithOrigin : kTerrainFormat;
  doc["frame"] = "world: z up, metres, radians";
  if (shifted) doc["frame_origin_m"] = Vec(frame_origin_m);
  doc["index"] = {{"resolution_m", index.resolution_m}, {"min_normal_z", index.min_normal_z}};
  ordered_json surfaces = ordered_json::array();
  for (const PlanarSurface& s : map_surfaces) {
    ordered_json b = ordered_json::array();
    for (const auto& p : s.boundary_W) b.push_back(Vec(p));
    ordered_json cov = ordered_json::array();
    for (int i = 0; i < 9; ++i) cov.push_back(s.normal_covariance(i / 3, i % 3));
    surfaces.push_back({{"normal", Vec(s.n_W)}, {"offset_m", s.offset_m}, {"boundary_m", b}, {"area_m2", s.area_m2},
                        {"inlier_count", s.inlier_count}, {"fit_rms_m", s.fit_rms_m}, {"normal_covariance", cov},
                        {"mu_s", s.mu_s}, {"traversable", s.traversable}});
  }
  doc["surfaces"] = std::move(surfaces);
  ordered_json edges = ordered_json::array();
  for (const Edge& e : map_edges)
    edges.push_back({{"a_m", Vec(e.a_W)}, {"b_m", Vec(e.b_W)}, {"surfaces", {e.surface1, e.surface2}},
                     {"dihedral_rad", e.dihedral_rad}, {"shape", ShapeName(e.shape)},
                     {"step_height_m", e.step_height_m}});
  doc["edges"] = std::move(edges);
  ordered_json pairs = ordered_json::array();
  for (const SurfacePair& p : map_pairs) pairs.push_back({{"surfaces", {p.surface1, p.surface2}}, {"edge", p.edge}});
  doc["pairs"] = std::move(pairs);
  return doc.dump(1) + "\n";
}

}  // namespace

std::string TerrainMapToJson(const TerrainMap& map) {
  return WriteTerrainJson(map.index_options(), map.frame_origin_m(), map.surfaces(), map.edges(), map.pairs());
}

std::string TerrainMapToJson(const TerrainMapParts& parts) {
  return WriteTerrainJson(parts.index, parts.frame_origin_m, parts.surfaces, parts.edges, parts.pairs);
}

namespace {

PlanarSurface ReadSurface(const Reader& rd, const json& o, const std::string& f) {
  rd.Keys(o, f, {"normal", "offset_m", "boundary_m", "area_m2", "inlier_count", "fit_rms_m", "normal_covariance",
                 "mu_s", "traversable"});
  PlanarSurface s;
  s.n_W = rd.Vec3(rd.At(o, f + ".", "normal"), f + ".normal");
  s.offset_m = rd.Number(rd.At(o, f + ".", "offset_m"), f + ".offset_m");
  const json& b = rd.At(o, f + ".", "boundary_m");
  if (!b.is_array()) rd.Fail(f + ".boundary_m", "must be an array of points");
  for (size_t k = 0; k < b.size(); ++k) s.boundary_W.push_back(rd.Vec3(b[k], f + ".boundary_m[" + std::to_string(k) + "]"));
  if (o.contains("area_m2")) s.area_m2 = rd.Number(o["area_m2"], f + ".area_m2");
  if (o.contains("inlier_count")) s.inlier_count = rd.Integer(o["inlier_count"], f + ".inlier_count");
  if (o.contains("fit_rms_m")) s.fit_rms_m = rd.Number(o["fit_rms_m"], f + ".fit_rms_m");
  if (o.contains("normal_covariance")) {
    const json& c = o["normal_covariance"];
    if (!c.is_array() || c.size() != 9) rd.Fail(f + ".normal_covariance", "must be 9 numbers (row-major 3 x 3)");
    for (int k = 0; k < 9; ++k) s.normal_covariance(k / 3, k % 3) = rd.Number(c[k], f + ".normal_covariance");
  }
  s.mu_s = rd.Number(rd.At(o, f + ".", "mu_s"), f + ".mu_s");
  if (o.contains("traversable")) {
    if (!o["traversable"].is_boolean()) rd.Fail(f + ".traversable", "must be true or false");
    s.traversable = o["traversable"].get<bool>();
  }
  return s;
}

Edge ReadEdge(const Reader& rd, const json& o, const std::string& f) {
  rd.Keys(o, f, {"a_m", "b_m", "surfaces", "dihedral_rad", "shape", "step_height_m"});
  Edge e;
  e.a_W = rd.Vec3(rd.At(o, f + ".", "a_m"), f + ".a_m");
  e.b_W = rd.Vec3(rd.At(o, f + ".", "b_m"), f + ".b_m");
  const json& ids = rd.At(o, f + ".", "surfaces");
  if (!ids.is_array() || ids.size() != 2) rd.Fail(f + ".surfaces", "must be two surface indices");
  e.surface1 = static_cast<SurfaceId>(rd.Integer(ids[0], f + ".surfaces[0]"));
  e.surface2 = static_cast<SurfaceId>(rd.Integer(ids[1], f + ".surfaces[1]"));
  if (o.contains("dihedral_rad")) e.dihedral_rad = rd.Number(o["dihedral_rad"], f + ".dihedral_rad");
  if (o.contains("step_height_m")) e.step_height_m = rd.Number(o["step_height_m"], f + ".step_height_m");
  const json& sh = rd.At(o, f + ".", "shape");
  const std::string name = sh.is_string() ? sh.get<std::string>() : "";
  if (name == "convex") e.shape = EdgeShape::kConvex;
  else if (name == "concave") e.shape = EdgeShape::kConcave;
  else if (name == "step") e.shape = EdgeShape::kStep;
  else rd.Fail(f + ".shape", sh.dump() + ": must be \"convex\", \"concave\" or \"step\"");
  return e;
}

SurfacePair ReadPair(const Reader& rd, const json& o, const std::string& f) {
  rd.Keys(o, f, {"surfaces", "edge"});
  const json& ids = rd.At(o, f + ".", "surfaces");
  if (!ids.is_array() || ids.size() != 2) rd.Fail(f + ".surfaces", "must be two surface indices");
  SurfacePair p;
  p.surface1 = static_cast<SurfaceId>(rd.Integer(ids[0], f + ".surfaces[0]"));
  p.surface2 = static_cast<SurfaceId>(rd.Integer(ids[1], f + ".surfaces[1]"));
  p.edge = o.contains("edge") ? static_cast<EdgeId>(rd.Integer(o["edge"], f + ".edge")) : -1;
  return p;
}

// The optional array `key` of the document, each element read by `read` as "key[i]".
template <class T, class ReadOne>
std::vector<T> ReadArray(const Reader& rd, const json& doc, const std::string& key, ReadOne read) {
  std::vector<T> out;
  auto it = doc.find(key);
  if (it == doc.end()) return out;
  if (!it->is_array()) rd.Fail(key, "must be an array");
  for (size_t i = 0; i < it->size(); ++i) out.push_back(read(rd, (*it)[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace

TerrainMap TerrainMapFromJson(std::string_view text, std::string_view source) {
  const json doc = Parse(text, source);
  const Reader rd(source);
  rd.Keys(doc, "", {"format", "frame", "frame_origin_m", "index", "surfaces", "edges", "pairs"});
  const int version = rd.FormatOf(doc, {kTerrainFormat, kTerrainFormatWithOrigin});
  Eigen::Vector3d frame_origin_m = Eigen::Vector3d::Zero();
  if (version == 2) frame_origin_m = rd.Vec3(rd.At(doc, "", "frame_origin_m"), "frame_origin_m");
  else if (doc.contains("frame_origin_m")) rd.Fail("frame_origin_m", std::string("needs format ") + kTerrainFormatWithOrigin);
  IndexOptions index;
  if (auto it = doc.find("index"); it != doc.end()) {
    rd.Keys(*it, "index", {"resolution_m", "min_normal_z"});
    if (it->contains("resolution_m")) index.resolution_m = rd.Number((*it)["resolution_m"], "index.resolution_m");
    if (it->contains("min_normal_z")) index.min_normal_z = rd.Number((*it)["min_normal_z"], "index.min_normal_z");
  }
  rd.At(doc, "", "surfaces");  // required
  std::vector<PlanarSurface> surfaces = ReadArray<PlanarSurface>(rd, doc, "surfaces", ReadSurface);
  std::vector<Edge> edges = ReadArray<Edge>(rd, doc, "edges", ReadEdge);
  std::vector<SurfacePair> pairs = ReadArray<SurfacePair>(rd, doc, "pairs", ReadPair);
  try {
    return TerrainMap(std::move(surfaces), std::move(edges), std::move(pairs), index, frame_origin_m);
  } catch (const std::invalid_argument& e) {
    throw DataError(std::string(source) + ": " + e.what());
  }
}

void SaveTerrainMap(const TerrainMap& map, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw DataError(path + ": cannot write");
  f << TerrainMapToJson(map);
  if (!f) throw DataError(path + ": write failed");
}

TerrainMap LoadTerrainMap(const std::string& path) { return TerrainMapFromJson(ReadFileToString(path), path); }

FrictionLabels FrictionLabelsFromJson(std::string_view text, std::string_view source) {
  const json doc = Parse(text, source);
  const Reader rd(source);
  rd.Keys(doc, "", {"format", "default_mu_s", "regions"});
  rd.Format(doc, kFrictionFormat);
  FrictionLabels out;
  out.default_mu_s = rd.Number(rd.At(doc, "", "default_mu_s"), "default_mu_s");
  if (!(out.default_mu_s > 0.0)) rd.Fail("default_mu_s", "must be > 0");
  if (auto it = doc.find("regions"); it != doc.end()) {
    if (!it->is_array()) rd.Fail("regions", "must be an array");
    for (size_t i = 0; i < it->size(); ++i) {
      const std::string f = "regions[" + std::to_string(i) + "]";
      const json& o = (*it)[i];
      rd.Keys(o, f, {"name", "mu_s", "polygon_m"});
      FrictionRegion r;
      if (o.contains("name")) {
        if (!o["name"].is_string()) rd.Fail(f + ".name", "must be a string");
        r.name = o["name"].get<std::string>();
      }
      r.mu_s = rd.Number(rd.At(o, f + ".", "mu_s"), f + ".mu_s");
      if (!(r.mu_s > 0.0)) rd.Fail(f + ".mu_s", "must be > 0");
      const json& poly = rd.At(o, f + ".", "polygon_m");
      if (!poly.is_array() || poly.size() < 3) rd.Fail(f + ".polygon_m", "must be at least 3 [x, y] points");
      for (size_t k = 0; k < poly.size(); ++k)
        r.polygon_xy.push_back(rd.Vec2(poly[k], f + ".polygon_m[" + std::to_string(k) + "]"));
      out.regions.push_back(std::move(r));
    }
  }
  return out;
}

FrictionLabels LoadFrictionLabels(const std::string& path) { return FrictionLabelsFromJson(ReadFileToString(path), path); }

}  // namespace slipnav::maps::io
