// PLY (ascii, binary_little_endian, binary_big_endian): the `vertex` element's x, y, z (any numeric
// type) and an optional mu_s; other elements are skipped. Our own reader rather than PCL's: PCL's
// PLYReader asserts on some malformed headers (found by fuzz/targets), which aborts the process.
//
// Format (Greg Turk, "The PLY Polygon File Format"): `ply`, `format F 1.0`, `comment`/`obj_info`
// lines, `element NAME COUNT` followed by its `property TYPE NAME` or `property list CTYPE ITYPE
// NAME` lines, `end_header`; then the elements in header order.

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>

#include "big_vector.h"
#include "point_fields.h"
#include "readers.h"

namespace slipnav::perception::internal {
namespace {

// PackedField datatype numbers (1 INT8 … 8 FLOAT64) of the PLY type names; 0 if unknown.
std::uint8_t Datatype(std::string_view t) {
  if (t == "char" || t == "int8") return 1;
  if (t == "uchar" || t == "uint8") return 2;
  if (t == "short" || t == "int16") return 3;
  if (t == "ushort" || t == "uint16") return 4;
  if (t == "int" || t == "int32") return 5;
  if (t == "uint" || t == "uint32") return 6;
  if (t == "float" || t == "float32") return 7;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct Property {
  std::string name;
  std::uint8_t type{0};
  std::uint8_t list_count_type{0};  // 0: a scalar
};
struct Element {
  std::string name;
  std::uint64_t count{0};
  std::vector<Property> props;
};

// Data after the header, read as a sequence of values (ascii words or binary numbers).
class Values {
 public:
  Values(const std::uint8_t* data, std::size_t size, bool ascii, bool big_endian)
      : p_(data), end_(data + size), ascii_(ascii), big_(big_endian) {}
  // The next value of type d; false at the end of the data or on a word that is not a number.
  bool Next(std::uint8_t d, double* v) {
    if (!ascii_) {
      const std::size_t n = SizeOf(d);
      if (static_cast<std::size_t>(end_ - p_) < n) return false;
      *v = DecodeValue(p_, d, big_);
      p_ += n;
      return true;
    }
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\n')) ++p_;
    const char* b = reinterpret_cast<const char*>(p_);
    while (p_ < end_ && !(*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\n')) ++p_;
    const char* e = reinterpret_cast<const char*>(p_);
    return b != e && ParseNumber(std::string_view(b, static_cast<std::size_t>(e - b)), v);
  }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  bool ascii_, big_;
};

// The header: format and elements with their properties, up to end_header.
struct PlyHeader {
  std::string format;
  std::vector<Element> elements;
};

// A property line's words after "property": a scalar or a list.
Property ParseProperty(const std::vector<std::string_view>& w, int line, const std::function<InputError(std::string)>& bad) {
  Property p;
  if (w.size() == 5 && w[1] == "list") {
    p.list_count_type = Datatype(w[2]);
    p.type = Datatype(w[3]);
    p.name = std::string(w[4]);
    if (p.list_count_type == 0 || p.list_count_type == 7 || p.list_count_type == 8 || p.type == 0)
      throw bad("property list '" + p.name + "': unknown types");
  } else if (w.size() == 3) {
    p.type = Datatype(w[1]);
    p.name = std::string(w[2]);
    if (p.type == 0) throw bad("property '" + p.name + "': unknown type '" + std::string(w[1]) + "'");
  } else {
    throw bad("malformed property line " + std::to_string(line));
  }
  return p;
}

PlyHeader ReadHeader(std::ifstream& f, const std::string& path) {
  const std::function<InputError(std::string)> bad = [&](const std::string& what) {
    return InputError(path + ": malformed PLY header: " + what);
  };
  std::string line;
  if (!std::getline(f, line) || Words(line).size() != 1 || Words(line)[0] != "ply")
    throw InputError(path + ": not a PLY file (the first line must be 'ply')");
  PlyHeader h;
  int lines = 1;
  for (;;) {
    if (!std::getline(f, line)) throw bad("no end_header (truncated header)");
    if (++lines > 10000 || line.size() > 100000) throw bad("no end_header within the first 10000 lines");
    if (line.find('\0') != std::string::npos) throw bad("a NUL byte in header line " + std::to_string(lines));
    const std::vector<std::string_view> w = Words(line);
    if (w.empty()) continue;
    if (w[0] == "end_header") break;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 || (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        throw bad("format must be ascii, binary_little_endian or binary_big_endian");
      h.format = std::string(w[1]);
    } else if (w[0] == "element") {
      Element e;
      if (w.size() != 3 || !(std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count).ec == std::errc()))
        throw bad("'element' needs a name and a count (line " + std::to_string(lines) + ")");
      e.name = std::string(w[1]);
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (h.elements.empty()) throw bad("a property before any element");
      h.elements.back().props.push_back(ParseProperty(w, lines, bad));
    } else {
      throw bad("unknown header line '" + std::string(w[0]) + "' (line " + std::to_string(lines) + ")");
    }
  }
  if (h.format.empty()) throw bad("no format line");
  return h;
}

InputError Truncated(const std::string& path, const std::string& where) {
  return InputError(path + ": truncated or malformed PLY data (" + where + ")");
}

// Reads past an instance of an element that is not the vertices.
void SkipInstance(const Element& e, std::uint64_t i, const std::string& path, Values* values) {
  double v = 0.0;
  for (const auto& p : e.props) {
    if (p.list_count_type == 0) {
      if (!values->Next(p.type, &v)) throw Truncated(path, e.name + " " + std::to_string(i));
      continue;
    }
    if (!values->Next(p.list_count_type, &v) || !(v >= 0.0) || v > static_cast<double>(values->left()))
      throw Truncated(path, e.name + " " + std::to_string(i) + ", list '" + p.name + "'");
    for (auto k = static_cast<std::uint64_t>(v); k > 0; --k)
      if (!values->Next(p.type, &v)) throw Truncated(path, e.name + " " + std::to_string(i) + ", list '" + p.name + "'");
  }
}

// The vertices: x, y, z and mu_s into FLOAT64 records, then the shared decoder.
void ReadVertices(const Element& e, const ReadOptions& opt, const std::string& path, Values* values, Cloud* out,
                  ReadReport* report) {
  PackedCloud pc;
  std::vector<int> field_of(e.props.size(), -1);  // property → its field in the records
  for (const char* name : {"x", "y", "z", "mu_s"})
    for (std::size_t j = 0; j < e.props.size(); ++j)
      if (e.props[j].name == name && e.props[j].list_count_type == 0 && field_of[j] < 0) {
        field_of[j] = static_cast<int>(pc.fields.size());
        pc.fields.push_back({name, static_cast<std::uint32_t>(8 * pc.fields.size()), 8, 1});
        break;
      }
  const std::size_t stride = std::max<std::size_t>(pc.fields.size(), 1);
  pc.point_step = 8 * stride;
  // Each vertex takes at least one byte of data: a count beyond that is a lie, refused before
  // anything is allocated for it.
  if (e.count > values->left()) throw Truncated(path, "the header announces " + std::to_string(e.count) + " vertices");
  BigVector<double> rec(static_cast<std::size_t>(e.count) * stride);
  for (std::uint64_t i = 0; i < e.count; ++i) {
    double v = 0.0;
    for (std::size_t j = 0; j < e.props.size(); ++j) {
      const Property& p = e.props[j];
      if (p.list_count_type != 0) {
        if (!values->Next(p.list_count_type, &v) || !(v >= 0.0) || v > static_cast<double>(values->left()))
          throw Truncated(path, "vertex " + std::to_string(i));
        for (auto k = static_cast<std::uint64_t>(v); k > 0; --k)
          if (!values->Next(p.type, &v)) throw Truncated(path, "vertex " + std::to_string(i));
        continue;
      }
      if (!values->Next(p.type, &v)) throw Truncated(path, "vertex " + std::to_string(i));
      if (field_of[j] >= 0) rec[i * stride + static_cast<std::size_t>(field_of[j])] = v;
    }
  }
  pc.data = reinterpret_cast<const std::uint8_t*>(rec.data());
  pc.data_size = rec.size() * sizeof(double);
  pc.n_points = static_cast<std::size_t>(e.count);
  AppendPacked(pc, Eigen::Isometry3d::Identity(), opt, path, out, report);
}

}  // namespace

Cloud ReadPly(const std::string& path, const ReadOptions& opt, ReadReport* report) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open");
  report->format = "ply";
  const PlyHeader h = ReadHeader(f, path);
  const Element* vertex = nullptr;
  for (const auto& e : h.elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) throw InputError(path + ": malformed PLY header: no 'vertex' element");
  CheckPointBudget(static_cast<std::int64_t>(std::min<std::uint64_t>(vertex->count, INT64_MAX)), opt.max_points, path);

  // The data, read whole (what the header announces is checked against it as it is read).
  const std::streamoff data_at = f.tellg();
  f.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(f.tellg() - data_at);
  f.seekg(data_at);
  BigVector<std::uint8_t> bytes(size);
  f.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (!f) throw InputError(path + ": cannot read the PLY data");
  Values values(bytes.data(), bytes.size(), h.format == "ascii", h.format == "binary_big_endian");
  Cloud out;
  for (const auto& e : h.elements) {
    if (&e == vertex) {
      ReadVertices(e, opt, path, &values, &out, report);
      break;  // elements after the vertices are not needed
    }
    // An element without properties takes no data, however many it counts; any other instance
    // takes at least a byte, so a count beyond the data left is a lie (refused without looping).
    if (e.props.empty()) continue;
    if (e.count > values.left()) throw Truncated(path, "the header announces " + std::to_string(e.count) + " " + e.name);
    for (std::uint64_t i = 0; i < e.count; ++i) SkipInstance(e, i, path, &values);
  }
  RequireSomePoints(out, *report, path);
  return out;
}

}  // namespace slipnav::perception::internal
