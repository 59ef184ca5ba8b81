// PCD (every version PCL writes: 0.5–0.7, with or without VIEWPOINT; ascii, binary and
// binary_compressed). Our own reader rather than PCL's: PCL's PCDReader trusts its header (a header
// without FIELDS, a NUL inside a line or a DATA line it half parses makes it read out of bounds or
// terminate; found by fuzz/targets), and it decodes through two buffers where one suffices.
//
// Format (PCL's documentation, "The PCD (Point Cloud Data) file format"): text header lines
// `VERSION`, `FIELDS`, `SIZE`, `TYPE` (I, U, F), `COUNT`, `WIDTH`, `HEIGHT`, `VIEWPOINT`, `POINTS`,
// `DATA` (last), '#' comments; then the data: ascii lines, binary records (array of structs), or
// binary_compressed: u32 compressed size, u32 uncompressed size and an LZF block of the fields one
// after the other (struct of arrays).

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "big_vector.h"
#include "point_fields.h"
#include "readers.h"

namespace slipnav::perception::internal {
namespace {

template <class T>
bool Parse(std::string_view s, T* v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
  return ec == std::errc() && p == s.data() + s.size();
}

// Datatype numbers of PackedField for a PCD TYPE and SIZE; 0 if the pair is not a PCD type.
std::uint8_t Datatype(char type, std::uint32_t size) {
  if (type == 'I') return size == 1 ? 1 : size == 2 ? 3 : size == 4 ? 5 : 0;
  if (type == 'U') return size == 1 ? 2 : size == 2 ? 4 : size == 4 ? 6 : 0;
  if (type == 'F') return size == 4 ? 7 : size == 8 ? 8 : 0;
  return 0;
}

// LZF decompression (the format of liblzf, which PCL uses): a control byte below 32 starts a run
// of ctrl + 1 literal bytes; otherwise a back reference of length (ctrl >> 5) + 2 (7: plus the next
// byte) at distance ((ctrl & 31) << 8) + next byte + 1. Every read and write is bounds-checked.
bool Lzf(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out, std::size_t out_size) {
  const std::uint8_t* ip = in;
  const std::uint8_t* const in_end = in + in_size;
  std::size_t op = 0;
  while (ip < in_end) {
    const unsigned ctrl = *ip++;
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1;
      if (static_cast<std::size_t>(in_end - ip) < len || out_size - op < len) return false;
      std::memcpy(out + op, ip, len);
      ip += len;
      op += len;
    } else {
      std::size_t len = ctrl >> 5;
      if (ip >= in_end) return false;
      if (len == 7) {
        len += *ip++;
        if (ip >= in_end) return false;
      }
      const std::size_t back = ((ctrl & 0x1f) << 8) + *ip++ + 1;
      len += 2;
      if (back > op || out_size - op < len) return false;
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];  // may overlap
    }
  }
  return op == out_size;
}

// The header's words, as read up to and including DATA. Not copyable: the views point into the
// lines it owns.
struct PcdHeader {
  PcdHeader() = default;
  PcdHeader(const PcdHeader&) = delete;
  PcdHeader& operator=(const PcdHeader&) = delete;
  std::vector<std::string_view> fields_w, size_w, type_w, count_w;
  std::string names_line, size_line, type_line, count_line;  // own the words above
  std::int64_t width{-1}, height{1}, points{-1};
  std::string data;  // ascii, binary or binary_compressed
};

void ReadHeader(std::ifstream& f, const std::string& path, PcdHeader* header) {
  auto bad = [&](const std::string& what) { return InputError(path + ": malformed PCD header: " + what); };
  PcdHeader& h = *header;
  std::string line;
  int lines = 0;
  while (h.data.empty()) {
    if (!std::getline(f, line)) throw bad("no DATA line (not a PCD file, or a truncated header)");
    if (++lines > 1000 || line.size() > 100000) throw bad("no DATA line within the first 1000 lines");
    if (line.find('\0') != std::string::npos) throw bad("a NUL byte in header line " + std::to_string(lines));
    const auto hash = line.find('#');
    const std::vector<std::string_view> w = Words(std::string_view(line).substr(0, hash));
    if (w.empty()) continue;
    const std::string_view key = w[0];
    auto one_int = [&](std::int64_t* v) {
      if (w.size() != 2 || !Parse(w[1], v) || *v < 0) throw bad(std::string(key) + " needs one count ≥ 0");
    };
    auto keep = [&](std::string* owner, std::vector<std::string_view>* words) {
      *owner = line.substr(0, hash);
      *words = Words(*owner);
      words->erase(words->begin());
    };
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      keep(&h.names_line, &h.fields_w);
    } else if (key == "SIZE") {
      keep(&h.size_line, &h.size_w);
    } else if (key == "TYPE") {
      keep(&h.type_line, &h.type_w);
    } else if (key == "COUNT") {
      keep(&h.count_line, &h.count_w);
    } else if (key == "WIDTH") {
      one_int(&h.width);
    } else if (key == "HEIGHT") {
      one_int(&h.height);
    } else if (key == "POINTS") {
      one_int(&h.points);
    } else if (key == "DATA") {
      if (w.size() != 2 || (w[1] != "ascii" && w[1] != "binary" && w[1] != "binary_compressed"))
        throw bad("DATA must be ascii, binary or binary_compressed");
      h.data = std::string(w[1]);
    } else {
      throw bad("unknown header line '" + std::string(key) + "' (line " + std::to_string(lines) + ")");
    }
  }
}

// The record layout the header declares (checked: counts, sizes, types, WIDTH × HEIGHT = POINTS),
// and each field's COUNT into *counts.
PackedCloud RecordLayout(PcdHeader* h, const ReadOptions& opt, const std::string& path,
                         std::vector<std::uint32_t>* counts) {
  auto bad = [&](const std::string& what) { return InputError(path + ": malformed PCD header: " + what); };
  const std::size_t nf = h->fields_w.size();
  if (nf == 0) throw bad("no FIELDS");
  if (h->size_w.size() != nf || h->type_w.size() != nf)
    throw bad("FIELDS, SIZE and TYPE must name as many fields (" + std::to_string(nf) + ")");
  if (!h->count_w.empty() && h->count_w.size() != nf) throw bad("COUNT must name as many fields as FIELDS");
  if (h->width < 0) h->width = h->points;
  if (h->width < 0) throw bad("no WIDTH or POINTS");
  if (h->points < 0) h->points = h->width * h->height;
  if (h->width * h->height != h->points)
    throw bad("WIDTH x HEIGHT = " + std::to_string(h->width * h->height) + " but POINTS = " + std::to_string(h->points));
  CheckPointBudget(h->points, opt.max_points, path);
  if (h->points == 0) throw InputError(path + ": the cloud is empty (0 points)");
  PackedCloud pc;
  pc.n_points = static_cast<std::size_t>(h->points);
  std::vector<std::uint32_t> sizes(nf);
  counts->assign(nf, 1);
  for (std::size_t k = 0; k < nf; ++k) {
    PackedField pf;
    pf.name = std::string(h->fields_w[k]);
    if (!Parse(h->size_w[k], &sizes[k]) || h->type_w[k].size() != 1 ||
        (pf.datatype = Datatype(h->type_w[k][0], sizes[k])) == 0)
      throw bad("field '" + pf.name + "': TYPE " + std::string(h->type_w[k]) + " with SIZE " +
                std::string(h->size_w[k]) + " is not a PCD type");
    if (!h->count_w.empty() && (!Parse(h->count_w[k], &(*counts)[k]) || (*counts)[k] == 0 || (*counts)[k] > 1'000'000))
      throw bad("field '" + pf.name + "': COUNT must be 1 to 10^6");
    pf.count = (*counts)[k];
    pf.offset = static_cast<std::uint32_t>(pc.point_step);
    pc.point_step += static_cast<std::size_t>(sizes[k]) * (*counts)[k];
    pc.fields.push_back(std::move(pf));
  }
  return pc;
}

// ascii data: one line a point, COUNT values a field, decoded as FLOAT64 records.
void ReadAscii(std::ifstream& f, const PackedCloud& pc, const std::vector<std::uint32_t>& counts, std::uint64_t left,
               const ReadOptions& opt, const std::string& path, Cloud* out, ReadReport* report) {
  const auto points = static_cast<std::int64_t>(pc.n_points);
  std::size_t values = 0;
  for (auto c : counts) values += c;
  PackedCloud dc = pc;
  dc.point_step = 8 * values;
  std::uint32_t off = 0;
  for (std::size_t k = 0; k < dc.fields.size(); ++k) {
    dc.fields[k].datatype = 8;
    dc.fields[k].offset = off;
    off += 8 * counts[k];
  }
  if (static_cast<std::uint64_t>(points) * values * 2 > left + 1)  // a value takes ≥ 2 bytes ("0 ")
    throw InputError(path + ": truncated PCD: the header announces " + std::to_string(points) +
                     " points, the file is too short for them");
  BigVector<std::uint8_t> buffer;
  buffer.resize(static_cast<std::size_t>(points) * dc.point_step);
  std::string line;
  for (std::int64_t i = 0; i < points; ++i) {
    if (!std::getline(f, line))
      throw InputError(path + ": truncated PCD: " + std::to_string(i) + " of " + std::to_string(points) +
                       " ascii points");
    const std::vector<std::string_view> w = Words(line);
    if (w.size() != values)
      throw InputError(path + ": ascii point " + std::to_string(i) + " has " + std::to_string(w.size()) +
                       " values, the header " + std::to_string(values));
    double* rec = reinterpret_cast<double*>(buffer.data() + static_cast<std::size_t>(i) * dc.point_step);
    for (std::size_t k = 0; k < values; ++k) {
      if (!ParseNumber(w[k], &rec[k]))
        throw InputError(path + ": ascii point " + std::to_string(i) + ": '" + std::string(w[k]) + "' is not a number");
    }
  }
  dc.data = buffer.data();
  dc.data_size = buffer.size();
  AppendPacked(dc, Eigen::Isometry3d::Identity(), opt, path, out, report);
}

// binary (array of structs) or binary_compressed (an LZF block of struct of arrays) data.
void ReadBinary(std::ifstream& f, PackedCloud pc, bool compressed, std::uint64_t left, const ReadOptions& opt,
                const std::string& path, Cloud* out, ReadReport* report) {
  const std::uint64_t bytes = static_cast<std::uint64_t>(pc.n_points) * pc.point_step;
  BigVector<std::uint8_t> buffer;
  if (!compressed) {
    if (bytes > left)
      throw InputError(path + ": truncated PCD: the header announces " + std::to_string(pc.n_points) + " points of " +
                       std::to_string(pc.point_step) + " bytes, the file holds " + std::to_string(left));
    buffer.resize(static_cast<std::size_t>(bytes));
    f.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(bytes));
    if (!f) throw InputError(path + ": cannot read the PCD data");
  } else {
    std::uint32_t sz[2] = {0, 0};
    f.read(reinterpret_cast<char*>(sz), sizeof(sz));
    if (!f) throw InputError(path + ": truncated PCD (binary_compressed data without its sizes)");
    if (sz[1] != bytes)
      throw InputError(path + ": binary_compressed data of " + std::to_string(sz[1]) + " bytes for " +
                       std::to_string(pc.n_points) + " points of " + std::to_string(pc.point_step) + " bytes");
    if (sz[0] > left - 8) throw InputError(path + ": truncated PCD (compressed data)");
    std::vector<std::uint8_t> packed(sz[0]);
    f.read(reinterpret_cast<char*>(packed.data()), sz[0]);
    buffer.resize(static_cast<std::size_t>(bytes));
    if (!f || !Lzf(packed.data(), packed.size(), buffer.data(), buffer.size()))
      throw InputError(path + ": binary_compressed PCD data does not decompress (corrupt or truncated)");
    // Struct of arrays: field k of point i at n·offset_k + i·size_k·count_k.
    pc.columnar = true;
  }
  pc.data = buffer.data();
  pc.data_size = buffer.size();
  AppendPacked(pc, Eigen::Isometry3d::Identity(), opt, path, out, report);
}

}  // namespace

Cloud ReadPcd(const std::string& path, const ReadOptions& opt, ReadReport* report) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open");
  report->format = "pcd";
  PcdHeader h;
  ReadHeader(f, path, &h);
  std::vector<std::uint32_t> counts;
  const PackedCloud pc = RecordLayout(&h, opt, path, &counts);
  report->organized = h.height > 1;
  const std::streamoff data_at = f.tellg();
  f.seekg(0, std::ios::end);
  const auto left = static_cast<std::uint64_t>(f.tellg() - data_at);
  f.seekg(data_at);
  Cloud out;
  if (h.data == "ascii") ReadAscii(f, pc, counts, left, opt, path, &out, report);
  else ReadBinary(f, pc, h.data == "binary_compressed", left, opt, path, &out, report);
  RequireSomePoints(out, *report, path);
  return out;
}

}  // namespace slipnav::perception::internal
