// Decoding packed point records.

#include "point_fields.h"

#include "big_vector.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <cstring>
#include <sstream>

namespace slipnav::perception::internal {
std::size_t SizeOf(std::uint8_t datatype) {
  switch (datatype) {
    case 1: case 2: return 1;
    case 3: case 4: return 2;
    case 5: case 6: case 7: return 4;
    case 8: return 8;
    default: return 0;
  }
}

double DecodeValue(const std::uint8_t* p, std::uint8_t datatype, bool big_endian) {
  std::uint8_t b[8];
  const std::size_t n = SizeOf(datatype);
  std::memcpy(b, p, n);
  if (big_endian) std::reverse(b, b + n);
  switch (datatype) {
    case 1: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
    case 2: { std::uint8_t v; std::memcpy(&v, b, 1); return v; }
    case 3: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
    case 4: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
    case 5: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    case 6: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
    case 7: { float v; std::memcpy(&v, b, 4); return v; }
    default: { double v; std::memcpy(&v, b, 8); return v; }
  }
}


std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  auto space = [&](std::size_t k) { return line[k] == ' ' || line[k] == '\t' || line[k] == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && space(i)) ++i;
    const std::size_t b = i;
    while (i < line.size() && !space(i)) ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

bool ParseNumber(std::string_view w, double* v) {
  const auto [q, ec] = std::from_chars(w.data(), w.data() + w.size(), *v);
  if (ec == std::errc() && q == w.data() + w.size()) return true;
  std::string low(w);
  for (auto& ch : low) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (low == "nan" || low == "-nan" || low == "+nan") { *v = std::numeric_limits<double>::quiet_NaN(); return true; }
  if (low == "inf" || low == "+inf" || low == "-inf") { *v = low[0] == '-' ? -HUGE_VAL : HUGE_VAL; return true; }
  return false;
}


namespace {

// The kilometre nearest to each coordinate of p: an origin that reads well in every output.
Eigen::Vector3d RoundOrigin(const Eigen::Vector3d& p) { return (p / 1000.0).array().round().matrix() * 1000.0; }

}  // namespace

bool ConditionPoint(Eigen::Vector3d* p, const Eigen::Isometry3d* T, const ReadOptions& options, bool first,
                    const std::string& source, ReadReport* report) {
  if (!p->allFinite()) {
    ++report->dropped_non_finite;
    return false;
  }
  // Exactly (0, 0, 0) once stored as float (a coordinate below 1e−45 m becomes 0 there too).
  if (static_cast<float>(p->x()) == 0.0f && static_cast<float>(p->y()) == 0.0f && static_cast<float>(p->z()) == 0.0f) {
    ++report->dropped_zero;
    return false;
  }
  if (options.metres_per_unit != 1.0) *p *= options.metres_per_unit;
  if (T) *p = *T * *p;
  if (first) {
    if (options.origin == OriginMode::kGiven) report->origin_m = options.origin_m;
    // Beyond 10^8 m (farther than any coordinate on Earth: UTM, ECEF, web Mercator) a coordinate
    // is corrupt, not georeferenced, and stays absurd.
    const double far = p->cwiseAbs().maxCoeff();
    if (options.origin == OriginMode::kAuto && far > options.float_safe_m && far <= 1.0e8)
      report->origin_m = RoundOrigin(*p);
  }
  *p -= report->origin_m;
  if (p->cwiseAbs().maxCoeff() > options.max_abs_coordinate_m) {
    const Eigen::Vector3d raw = *p + report->origin_m;
    std::ostringstream os;
    os.precision(12);
    os << source << ": absurd coordinate (" << raw.x() << ", " << raw.y() << ", " << raw.z() << ") m";
    if (!report->origin_m.isZero())
      os << ", (" << p->x() << ", " << p->y() << ", " << p->z() << ") m from the origin (" << report->origin_m.x()
         << ", " << report->origin_m.y() << ", " << report->origin_m.z() << ")";
    os << ": beyond " << options.max_abs_coordinate_m
       << " m (a corrupt file? not metres: --units mm|cm? far from the rest of the cloud: --origin x,y,z)";
    throw InputError(os.str());
  }
  report->extent_m.extend(*p);
  return true;
}

void AppendPacked(const PackedCloud& in, const Eigen::Isometry3d& T, const ReadOptions& options,
                  const std::string& source, Cloud* out, ReadReport* report) {
  const PackedField* f[3] = {nullptr, nullptr, nullptr};
  const PackedField* mu = nullptr;
  const PackedField* ring = nullptr;
  for (const auto& field : in.fields) {
    report->fields.push_back(field.name);
    if (field.name == "x") f[0] = &field;
    if (field.name == "y") f[1] = &field;
    if (field.name == "z") f[2] = &field;
    if (field.name == "mu_s") mu = &field;
    if (field.name == "ring") ring = &field;
  }
  for (int k = 0; k < 3; ++k) {
    const char* axis = k == 0 ? "x" : k == 1 ? "y" : "z";
    if (!f[k]) throw InputError(source + ": no '" + axis + "' field (a point cloud needs x, y and z)");
    if (SizeOf(f[k]->datatype) == 0)
      throw InputError(source + ": field '" + axis + "' has unknown datatype " + std::to_string(f[k]->datatype));
    if (f[k]->offset + SizeOf(f[k]->datatype) > in.point_step)
      throw InputError(source + ": field '" + axis + "' lies outside the point record");
  }
  if (mu && (SizeOf(mu->datatype) == 0 || mu->offset + SizeOf(mu->datatype) > in.point_step)) mu = nullptr;
  if (ring && (SizeOf(ring->datatype) == 0 || ring->offset + SizeOf(ring->datatype) > in.point_step)) ring = nullptr;
  if (in.point_step == 0 || in.n_points > in.data_size / in.point_step)  // (no overflow of n·step)
    throw InputError(source + ": truncated: " + std::to_string(in.n_points) + " points of " +
                     std::to_string(in.point_step) + " bytes need " + std::to_string(in.n_points * in.point_step) +
                     " bytes, the data has " + std::to_string(in.data_size));
  report->points_in_file += static_cast<std::int64_t>(in.n_points);
  const Eigen::Isometry3d* moved = T.matrix().isIdentity(0.0) ? nullptr : &T;
  if (mu && out->mu_s.size() != out->points.size()) mu = nullptr;  // mixed inputs: keep it consistent
  if (ring && out->ring.size() != out->points.size()) ring = nullptr;
  if (!ring) out->ring.clear();  // a message without the field: no beam for any point
  ReserveOnHugePages(&out->points, out->points.size() + in.n_points);
  // Where field `fd` of point i lies (records, or columns: see PackedCloud::columnar).
  auto at = [&](const PackedField& fd, std::size_t i) {
    return in.columnar ? in.data + in.n_points * fd.offset + i * SizeOf(fd.datatype) * fd.count
                       : in.data + i * in.point_step + fd.offset;
  };
  for (std::size_t i = 0; i < in.n_points; ++i) {
    Eigen::Vector3d p(DecodeValue(at(*f[0], i), f[0]->datatype, in.big_endian),
                      DecodeValue(at(*f[1], i), f[1]->datatype, in.big_endian),
                      DecodeValue(at(*f[2], i), f[2]->datatype, in.big_endian));
    if (!ConditionPoint(&p, moved, options, out->points.empty(), source, report)) continue;
    out->points.push_back(p.cast<float>());
    if (mu) {
      const double m = DecodeValue(at(*mu, i), mu->datatype, in.big_endian);
      if (!(std::isfinite(m) && m > 0.0 && m < 1.0e3))
        throw InputError(source + ": field 'mu_s' of point " + std::to_string(i) + " is " + std::to_string(m) +
                         ": a static friction coefficient must be a positive finite number");
      out->mu_s.push_back(static_cast<float>(m));
    }
    if (ring) {
      const double b = DecodeValue(at(*ring, i), ring->datatype, in.big_endian);
      if (!(b >= 0.0 && b <= 65535.0 && b == std::floor(b)))
        throw InputError(source + ": field 'ring' of point " + std::to_string(i) + " is " + std::to_string(b) +
                         ": a beam index must be a whole number in [0, 65535]");
      out->ring.push_back(static_cast<std::uint16_t>(b));
    }
  }
}

void CheckPointBudget(std::int64_t points, std::int64_t max_points, const std::string& source) {
  if (points <= max_points) return;
  throw InputError(source + ": " + std::to_string(points) + " points: above the limit of " + std::to_string(max_points) +
                   " (the pipeline needs about 120 bytes a point at its peak); crop or downsample the cloud, or raise "
                   "the limit (--max-points)");
}

std::string DescribeBagTopics(const std::vector<TopicSummary>& topics, std::string_view cloud_type) {
  std::string clouds, others;
  for (const TopicSummary& t : topics) {
    if (t.type == cloud_type)
      clouds += (clouds.empty() ? "" : ", ") + t.topic + " (" + std::to_string(t.messages) +
                (t.messages == 1 ? " message)" : " messages)");
    else
      others += (others.empty() ? "" : ", ") + t.topic + " [" + t.type + "]";
  }
  if (!clouds.empty()) return "the bag's PointCloud2 topics: " + clouds;
  return "the bag has no PointCloud2 topic (" + (others.empty() ? std::string("no topics") : others) + ")";
}

void RequireSomeBagPoints(const Cloud& cloud, const ReadReport& report, const ReadOptions& options,
                          const std::string& path) {
  if (cloud.points.empty() && report.skipped_no_transform > 0)
    throw InputError(path + ": none of the " + std::to_string(report.skipped_no_transform) + " clouds on '" +
                     options.topic + "' has a transform to '" + report.fixed_frame +
                     "' at its stamp in the bag's /tf (--fixed-frame, or --no-tf to read them as recorded)");
  RequireSomePoints(cloud, report, path);
}

void ThrowEmptyWindow(const std::string& path, const ReadOptions& options, double span_s) {
  char window[160];
  std::snprintf(window, sizeof window, "' from %g s to %g s (--start, --end): the recording spans %.3f s",
                options.start_s, options.end_s, span_s);
  throw InputError(path + ": no messages on topic '" + options.topic + window);
}

void RequireSomePoints(const Cloud& cloud, const ReadReport& report, const std::string& source) {
  if (!cloud.points.empty()) return;
  if (report.points_in_file == 0) throw InputError(source + ": the cloud is empty (0 points)");
  throw InputError(source + ": all " + std::to_string(report.points_in_file) + " points are invalid (" +
                   std::to_string(report.dropped_non_finite) + " non-finite, " + std::to_string(report.dropped_zero) +
                   " at (0, 0, 0))");
}

}  // namespace slipnav::perception::internal
