// Costmap files.

#include "slipnav/traversability/costmap_files.h"
#include "slipnav/common/errors.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace slipnav::traversability {
namespace {

void WritePgm(const std::string& path, const Costmap& cm, int heading) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw DataError(path + ": cannot write");
  out << "P5\n# slipnav costmap: 255 * Isg, 0 where there is no ground\n" << cm.width << " " << cm.height << "\n255\n";
  std::string row(static_cast<size_t>(cm.width), '\0');
  for (int r = cm.height - 1; r >= 0; --r) {  // the image's first row is the highest y
    for (int c = 0; c < cm.width; ++c)
      row[static_cast<size_t>(c)] = static_cast<char>(CostmapPixel(heading < 0 ? cm.WorstAt(r, c) : cm.At(heading, r, c)));
    out.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
  if (!out) throw DataError(path + ": write failed");
}

void WriteYaml(const std::string& path, const std::string& image, const Costmap& cm, double threshold,
               const std::string& what) {
  std::ofstream out(path);
  if (!out) throw DataError(path + ": cannot write");
  out.precision(10);
  out << "# slipnav costmap (" << what << "): lethal where Isg < " << threshold << "\n";
  if (!cm.frame_origin_m.isZero(0.0))
    out << "# origin in the map's frame, which is the recording's frame shifted by frame_origin_m = ["
        << cm.frame_origin_m.x() << ", " << cm.frame_origin_m.y() << ", " << cm.frame_origin_m.z()
        << "] (layers.json)\n";
  out << "image: " << image << "\nresolution: " << cm.resolution_m << "\norigin: [" << cm.origin_xy.x() << ", "
      << cm.origin_xy.y() << ", 0.0]\nnegate: 0\noccupied_thresh: " << 1.0 - threshold
      << "\nfree_thresh: 0.1\nmode: scale\n";
  if (!out) throw DataError(path + ": write failed");
}

// The worst case in map_saver's three values: lethal 0, free 254, unknown 205 (no ground).
void WriteTrinary(const std::string& dir, const Costmap& cm, double threshold) {
  const std::string pgm = dir + "/worst_trinary.pgm", yaml = dir + "/worst_trinary.yaml";
  std::ofstream out(pgm, std::ios::binary);
  if (!out) throw DataError(pgm + ": cannot write");
  out << "P5\n# slipnav costmap, worst case: 0 lethal (Isg < " << threshold << "), 254 free, 205 unknown (no ground)\n"
      << cm.width << " " << cm.height << "\n255\n";
  std::string row(static_cast<size_t>(cm.width), '\0');
  for (int r = cm.height - 1; r >= 0; --r) {
    for (int c = 0; c < cm.width; ++c) row[static_cast<size_t>(c)] = static_cast<char>(TrinaryPixel(cm.WorstAt(r, c), threshold));
    out.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
  if (!out) throw DataError(pgm + ": write failed");
  std::ofstream y(yaml);
  if (!y) throw DataError(yaml + ": cannot write");
  y.precision(10);
  y << "# slipnav costmap (worst case over headings, three values): lethal where Isg < " << threshold
    << ", unknown where there is no ground\nimage: worst_trinary.pgm\nresolution: " << cm.resolution_m << "\norigin: ["
    << cm.origin_xy.x() << ", " << cm.origin_xy.y() << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    << "mode: trinary\n";
  if (!y) throw DataError(yaml + ": write failed");
}

}  // namespace

int TrinaryPixel(float isg, double threshold) {
  if (!std::isfinite(isg)) return 205;
  return isg < threshold ? 0 : 254;
}

int CostmapPixel(float isg) {
  if (!std::isfinite(isg)) return 0;
  return static_cast<int>(std::lround(255.0 * std::clamp(static_cast<double>(isg), 0.0, 1.0)));
}

void WriteCostmapFiles(const Costmap& cm, double threshold, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  WritePgm((d / "worst.pgm").string(), cm, -1);
  WriteYaml((d / "worst.yaml").string(), "worst.pgm", cm, threshold, "worst case over headings");
  WriteTrinary(d.string(), cm, threshold);
  for (int k = 0; k < cm.headings; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "heading_%02d", k);
    WritePgm((d / (std::string(name) + ".pgm")).string(), cm, k);
    char what[64];
    std::snprintf(what, sizeof what, "heading %.2f deg", slip::RadToDeg(cm.YawRad(k)));
    WriteYaml((d / (std::string(name) + ".yaml")).string(), std::string(name) + ".pgm", cm, threshold, what);
  }
  // Raw layers: float32, little-endian (x86/ARM), layer-major, row 0 at the lowest y, NaN unknown.
  const std::string f32 = (d / "layers.f32").string();
  std::ofstream raw(f32, std::ios::binary);
  if (!raw) throw DataError(f32 + ": cannot write");
  raw.write(reinterpret_cast<const char*>(cm.worst.data()), static_cast<std::streamsize>(cm.worst.size() * sizeof(float)));
  raw.write(reinterpret_cast<const char*>(cm.isg.data()), static_cast<std::streamsize>(cm.isg.size() * sizeof(float)));
  if (!raw) throw DataError(f32 + ": write failed");
  std::ofstream js((d / "layers.json").string());
  js.precision(10);
  js << "{\n  \"format\": \"slipnav-costmap/1\",\n  \"file\": \"layers.f32\",\n  \"dtype\": \"float32 little-endian\",\n"
     << "  \"width\": " << cm.width << ",\n  \"height\": " << cm.height << ",\n  \"resolution_m\": " << cm.resolution_m
     << ",\n  \"origin_m\": [" << cm.origin_xy.x() << ", " << cm.origin_xy.y() << "],\n"
     << "  \"frame_origin_m\": [" << cm.frame_origin_m.x() << ", " << cm.frame_origin_m.y() << ", "
     << cm.frame_origin_m.z() << "],\n"
     << "  \"frame\": \"the terrain map's: the recording's frame shifted by frame_origin_m (zero: not shifted)\",\n"
     << "  \"layout\": \"layer-major; row 0 at the lowest y, column 0 at the lowest x; cell (r, c) centred at "
        "origin + ((c + 0.5), (r + 0.5)) * resolution\",\n"
     << "  \"values\": \"Isg in [0, 1]; NaN where there is no ground; 0 for a pose rejected for another reason\",\n"
     << "  \"threshold\": " << threshold << ",\n  \"layers\": [\"worst\"";
  for (int k = 0; k < cm.headings; ++k) js << ", \"yaw_deg " << slip::RadToDeg(cm.YawRad(k)) << "\"";
  js << "]\n}\n";
  if (!js) throw DataError((d / "layers.json").string() + ": write failed");
}

}  // namespace slipnav::traversability
