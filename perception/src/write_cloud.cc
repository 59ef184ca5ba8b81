// PCD and coloured PLY output. The formats are those PCL reads and writes (PCD v0.7; PLY 1.0 binary
// little endian); binary_compressed PCD is the LZF block of liblzf, the compressor PCL's own writer
// copies.

#include <lzf.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "slipnav/common/errors.h"
#include "slipnav/perception/cloud.h"

namespace slipnav::perception {
namespace {

std::string PcdHeader(bool with_mu, std::size_t n, const std::string& encoding) {
  const std::string count = std::to_string(n);
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
  h += with_mu ? "FIELDS x y z mu_s\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
               : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  h += "WIDTH " + count + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + count + "\nDATA " + encoding + "\n";
  return h;
}

// binary_compressed: the fields one after the other (all x, then all y, ...), LZF-compressed, after
// the compressed and the uncompressed size as little-endian u32.
std::vector<char> CompressedFields(const Cloud& cloud, bool with_mu, const std::string& path) {
  const std::size_t n = cloud.points.size(), fields = with_mu ? 4 : 3;
  const std::size_t raw_size = 4 * fields * n;
  if (raw_size > std::numeric_limits<std::uint32_t>::max() / 2)
    throw DataError(path + ": " + std::to_string(n) + " points are too many for a binary_compressed PCD file "
                    "(its sizes are 32-bit); write it as binary");
  std::vector<float> raw(fields * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 3; ++k) raw[k * n + i] = cloud.points[i][static_cast<int>(k)];
  if (with_mu) std::memcpy(&raw[3 * n], cloud.mu_s.data(), 4 * n);
  // LZF expands incompressible data by at most one byte in 32.
  std::vector<char> out(8 + raw_size + raw_size / 32 + 64);
  const unsigned packed = raw_size == 0 ? 0u
                                        : lzf_compress(raw.data(), static_cast<unsigned>(raw_size), out.data() + 8,
                                                       static_cast<unsigned>(out.size() - 8));
  if (raw_size != 0 && packed == 0) throw DataError(path + ": LZF compression of the PCD data failed");
  const std::uint32_t sizes[2] = {packed, static_cast<std::uint32_t>(raw_size)};
  std::memcpy(out.data(), sizes, 8);
  out.resize(8 + packed);
  return out;
}

void WriteOrThrow(const std::string& path, const std::string& header, const char* data, std::size_t size) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw DataError(path + ": cannot open for writing");
  f.write(header.data(), static_cast<std::streamsize>(header.size()));
  f.write(data, static_cast<std::streamsize>(size));
  f.close();
  if (!f) throw DataError(path + ": cannot write the file (disk full?)");
}

// The header, then n records of `step` bytes that fill(i, bytes) writes, 64 k records at a time (a
// buffer of the whole file would double a large cloud's memory).
template <class Fill>
void WriteRecords(const std::string& path, const std::string& header, std::size_t n, std::size_t step, Fill fill) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw DataError(path + ": cannot open for writing");
  f.write(header.data(), static_cast<std::streamsize>(header.size()));
  constexpr std::size_t kBlock = std::size_t{1} << 16;
  std::vector<char> block(step * std::min(n, kBlock));
  for (std::size_t b = 0; b < n && f; b += kBlock) {
    const std::size_t e = std::min(n, b + kBlock);
    for (std::size_t i = b; i < e; ++i) fill(i, &block[step * (i - b)]);
    f.write(block.data(), static_cast<std::streamsize>(step * (e - b)));
  }
  f.close();
  if (!f) throw DataError(path + ": cannot write the file (disk full?)");
}

// Golden-angle hues: neighbouring ids get far-apart colours; unlabelled points are grey.
void LabelColour(std::int32_t label, std::uint8_t rgb[3]) {
  if (label < 0) {
    rgb[0] = rgb[1] = rgb[2] = 128;
    return;
  }
  const double h = std::fmod(label * 137.50776405, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = 1; g = x; break;
    case 1: r = x; g = 1; break;
    case 2: g = 1; b = x; break;
    case 3: g = x; b = 1; break;
    case 4: r = x; b = 1; break;
    default: r = 1; b = x; break;
  }
  rgb[0] = static_cast<std::uint8_t>(40 + 215 * r);
  rgb[1] = static_cast<std::uint8_t>(40 + 215 * g);
  rgb[2] = static_cast<std::uint8_t>(40 + 215 * b);
}

}  // namespace

void WritePcd(const std::string& path, const Cloud& cloud, const std::string& encoding) {
  if (encoding != "binary_compressed" && encoding != "binary" && encoding != "ascii")
    throw std::invalid_argument("PCD encoding '" + encoding + "': use binary_compressed, binary or ascii");
  const bool with_mu = cloud.mu_s.size() == cloud.points.size() && !cloud.mu_s.empty();
  const std::size_t n = cloud.points.size();
  const std::string header = PcdHeader(with_mu, n, encoding);
  if (encoding == "binary_compressed") {
    const std::vector<char> data = CompressedFields(cloud, with_mu, path);
    WriteOrThrow(path, header, data.data(), data.size());
  } else if (encoding == "binary") {
    WriteRecords(path, header, n, with_mu ? 16 : 12, [&](std::size_t i, char* bytes) {
      std::memcpy(bytes, cloud.points[i].data(), 12);
      if (with_mu) std::memcpy(bytes + 12, &cloud.mu_s[i], 4);
    });
  } else {
    // %.9g: every float reads back bit for bit.
    std::string text;
    text.reserve(n * 48);
    char line[96];
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3f& p = cloud.points[i];
      const int len = with_mu ? std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g\n", p.x(), p.y(), p.z(),
                                              static_cast<double>(cloud.mu_s[i]))
                              : std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", p.x(), p.y(), p.z());
      text.append(line, static_cast<std::size_t>(len));
    }
    WriteOrThrow(path, header, text.data(), text.size());
  }
}

void WriteLabelledPly(const std::string& path, const std::vector<Eigen::Vector3f>& points,
                      const std::vector<std::int32_t>& labels) {
  const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(points.size()) +
                             "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                             "property uchar green\nproperty uchar blue\nend_header\n";
  WriteRecords(path, header, points.size(), 15, [&](std::size_t i, char* bytes) {
    std::memcpy(bytes, points[i].data(), 12);
    std::uint8_t rgb[3];
    LabelColour(i < labels.size() ? labels[i] : -1, rgb);
    std::memcpy(bytes + 12, rgb, 3);
  });
}

}  // namespace slipnav::perception
