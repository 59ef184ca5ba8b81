// Whitespace- or comma-separated text: x y z [more columns], an optional header line of names
// (a column named mu_s is the friction field), '#' comments.

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <fstream>
#include <sstream>

#include "point_fields.h"
#include "readers.h"

namespace slipnav::perception::internal {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ' ' || ch == '\t' || ch == ',' || ch == ';' || ch == '\r') {
      if (!cur.empty()) out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur.push_back(ch);
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

bool ToDouble(const std::string& s, double* v) {
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, *v);
  if (ec == std::errc() && p == end) return true;
  // from_chars rejects "nan"/"inf" spellings such as "NaN": accept them as non-finite values.
  std::string low;
  for (char c : s) low.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (low == "nan" || low == "-nan" || low == "+nan") { *v = std::numeric_limits<double>::quiet_NaN(); return true; }
  if (low == "inf" || low == "+inf" || low == "-inf") { *v = low[0] == '-' ? -HUGE_VAL : HUGE_VAL; return true; }
  return false;
}

}  // namespace

Cloud ReadText(const std::string& path, const ReadOptions& opt, ReadReport* report) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  report->format = "text";
  Cloud out;
  std::string line;
  std::int64_t line_no = 0;
  int ix = 0, iy = 1, iz = 2, imu = -1;
  bool header_seen = false, data_seen = false;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const std::vector<std::string> tok = Split(line);
    if (tok.empty()) continue;
    std::vector<double> v(tok.size());
    bool numeric = true;
    for (std::size_t k = 0; k < tok.size() && numeric; ++k) numeric = ToDouble(tok[k], &v[k]);
    if (!numeric) {
      if (header_seen || data_seen)
        throw InputError(path + ":" + std::to_string(line_no) + ": not a number in '" + line + "'");
      header_seen = true;
      ix = iy = iz = -1;
      for (std::size_t k = 0; k < tok.size(); ++k) {
        report->fields.push_back(tok[k]);
        if (tok[k] == "x" || tok[k] == "X") ix = static_cast<int>(k);
        if (tok[k] == "y" || tok[k] == "Y") iy = static_cast<int>(k);
        if (tok[k] == "z" || tok[k] == "Z") iz = static_cast<int>(k);
        if (tok[k] == "mu_s") imu = static_cast<int>(k);
      }
      if (ix < 0 || iy < 0 || iz < 0)
        throw InputError(path + ":" + std::to_string(line_no) + ": the header names no x, y and z columns");
      columns = tok.size();
      continue;
    }
    if (!data_seen && !header_seen) {
      if (tok.size() < 3)
        throw InputError(path + ":" + std::to_string(line_no) + ": need at least 3 columns (x y z), got " +
                         std::to_string(tok.size()));
      columns = tok.size();
      report->fields = {"x", "y", "z"};
    }
    data_seen = true;
    if (tok.size() != columns)
      throw InputError(path + ":" + std::to_string(line_no) + ": " + std::to_string(tok.size()) +
                       " columns where the first line had " + std::to_string(columns));
    ++report->points_in_file;
    if (report->points_in_file > opt.max_points) CheckPointBudget(report->points_in_file, opt.max_points, path);
    Eigen::Vector3d p(v[ix], v[iy], v[iz]);
    if (!ConditionPoint(&p, nullptr, opt, out.points.empty(), path + ":" + std::to_string(line_no),
                        report))
      continue;
    out.points.push_back(p.cast<float>());
    if (imu >= 0) out.mu_s.push_back(static_cast<float>(v[imu]));
  }
  if (in.bad()) throw InputError(path + ": read error");
  RequireSomePoints(out, *report, path);
  return out;
}

}  // namespace slipnav::perception::internal
