// OctoMap `.bt` files.

#include "slipnav/maps/io/occupancy.h"
#include "slipnav/common/errors.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <octomap/OcTree.h>

namespace slipnav::maps::io {
namespace {

constexpr const char* kFrameOriginComment = "# slipnav frame_origin_m";

// The frame_origin_m comment among the header's lines (before "data"), or zero.
Eigen::Vector3d ReadFrameOrigin(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  const std::string key = kFrameOriginComment;
  for (int k = 0; k < 64 && std::getline(in, line) && line.rfind("data", 0) != 0; ++k) {
    if (line.rfind(key, 0) != 0) continue;
    std::istringstream values(line.substr(key.size()));
    Eigen::Vector3d o;
    if (!(values >> o.x() >> o.y() >> o.z()) || !o.allFinite())
      throw DataError(path + ": malformed '" + key + "' line: expected three finite numbers [m]");
    return o;
  }
  return Eigen::Vector3d::Zero();
}

// OctoMap reports progress ("Writing N nodes to output stream... done.") on std::cout and std::cerr.
class QuietStdout {
 public:
  QuietStdout() : out_(std::cout.rdbuf(nullptr)), err_(std::cerr.rdbuf(nullptr)) {}
  ~QuietStdout() {
    std::cout.rdbuf(out_);
    std::cout.clear();
    std::cerr.rdbuf(err_);
    std::cerr.clear();
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  std::streambuf* out_;
  std::streambuf* err_;
};

// OctoMap's own header parser (a protected static member), so that the check reads the header
// exactly as readBinary() will. Never instantiated.
struct HeaderReader : octomap::AbstractOcTree {
  using octomap::AbstractOcTree::readHeader;
};

}  // namespace

void CheckOccupancyBt(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open the OctoMap");
  auto bad = [&](const std::string& what) { return std::runtime_error(path + ": not a valid OctoMap .bt file: " + what); };
  std::string line;
  const std::string magic = "# Octomap OcTree binary file";
  if (!std::getline(in, line) || line.compare(0, magic.size(), magic) != 0)
    throw bad("the first line must be '" + magic + "'");
  std::string id;
  unsigned size = 0;
  double res = 0.0;
  {
    QuietStdout quiet;
    if (!HeaderReader::readHeader(in, id, size, res)) throw bad("malformed header (id, size, res, data)");
  }
  if (id != "OcTree") throw bad("tree type '" + id + "' (slipnav reads OcTree)");
  if (!(res >= 1e-4 && res <= 100.0)) throw bad("resolution " + std::to_string(res) + " m outside [1e-4, 100] m");
  if (size == 0) return;
  // The node stream, as OccupancyOcTreeBase::readBinaryNode reads it: per node two bytes of 2-bit
  // child codes (children 0–3, then 4–7; bit 2i set alone = free leaf, bit 2i+1 alone = occupied
  // leaf, both = a child with children, read next, depth first). 16 levels below the root at most.
  const std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  std::uint64_t nodes = 1;  // the root
  struct Frame { int depth; int child; unsigned codes; };
  std::vector<Frame> stack;
  auto read_node = [&](int depth) {
    if (data.size() - pos < 2) throw bad("the node data ends early");
    const unsigned codes = static_cast<unsigned char>(data[pos]) | (static_cast<unsigned char>(data[pos + 1]) << 8);
    pos += 2;
    for (int i = 0; i < 8; ++i)
      if ((codes >> (2 * i)) & 3u) ++nodes;
    if (nodes > size) throw bad("more nodes than the header's size " + std::to_string(size));
    stack.push_back({depth, 0, codes});
  };
  read_node(0);
  while (!stack.empty()) {
    Frame& f = stack.back();
    if (f.child == 8) {
      stack.pop_back();
      continue;
    }
    const int i = f.child++;
    if (((f.codes >> (2 * i)) & 3u) != 3u) continue;
    if (f.depth + 1 >= 16) throw bad("a node below the tree's 16 levels");
    read_node(f.depth + 1);
  }
  if (nodes != size) throw bad(std::to_string(nodes) + " nodes, the header says " + std::to_string(size));
}

void WriteOccupancyBt(const std::string& path, const OccupancyMap& occupancy) {
  if (!(occupancy.resolution_m > 0.0)) throw DataError(path + ": OctoMap resolution must be > 0");
  QuietStdout quiet_all;
  octomap::OcTree tree(occupancy.resolution_m);
  for (const auto& p : occupancy.occupied_W) tree.updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                                    static_cast<float>(p.z())), true, true);
  tree.updateInnerOccupancy();
  tree.toMaxLikelihood();
  tree.prune();
  std::ostringstream bt;
  // writeBinaryConst: writeBinary() would run both passes above once more.
  if (!tree.writeBinaryConst(bt)) throw DataError(path + ": cannot write the OctoMap");
  std::string bytes = bt.str();
  if (!occupancy.frame_origin_m.isZero(0.0)) {
    // OctoMap's header invites comments after its first line ("feel free to add / change comments").
    char line[160];
    std::snprintf(line, sizeof line, "%s %.17g %.17g %.17g\n", kFrameOriginComment, occupancy.frame_origin_m.x(),
                  occupancy.frame_origin_m.y(), occupancy.frame_origin_m.z());
    bytes.insert(bytes.find('\n') + 1, line);
  }
  std::ofstream out(path, std::ios::binary);
  const bool ok = out && out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())) && out.flush();
  if (!ok) throw DataError(path + ": cannot write the OctoMap");
}

OccupancyMap ReadOccupancyBt(const std::string& path) {
  if (!std::filesystem::exists(path)) throw DataError(path + ": no such file");
  CheckOccupancyBt(path);
  octomap::OcTree tree(0.1);
  std::ifstream in(path, std::ios::binary);
  bool ok;
  {
    QuietStdout quiet;
    ok = in && tree.readBinary(in);
  }
  if (!ok) throw DataError(path + ": not a readable OctoMap .bt file");
  const double res = tree.getResolution();
  if (!(res >= 1e-4 && res <= 100.0))
    throw DataError(path + ": OctoMap resolution " + std::to_string(res) + " m outside [1e-4, 100] m");
  // A pruned leaf stands for a cube of n³ finest cells, listed one by one below: count them first,
  // so that a file whose leaves stand for more cells than memory holds is refused, not expanded
  // (a 16-level tree has up to 2^48 cells; found by fuzz/targets).
  constexpr std::uint64_t kMaxCells = 20'000'000;
  std::uint64_t cells = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end && cells <= kMaxCells; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const auto n = static_cast<std::uint64_t>(std::max(1L, std::lround(it.getSize() / tree.getResolution())));
    cells += n * n * n;
  }
  if (cells > kMaxCells)
    throw DataError(path + ": the OctoMap's occupied leaves stand for more than " + std::to_string(kMaxCells) +
                             " cells at its resolution of " + std::to_string(tree.getResolution()) + " m");
  OccupancyMap occupancy;
  occupancy.resolution_m = res;
  occupancy.frame_origin_m = ReadFrameOrigin(path);
  std::vector<Eigen::Vector3d>& out = occupancy.occupied_W;
  out.reserve(cells);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const octomap::point3d c = it.getCoordinate();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          out.emplace_back(c.x() - size / 2 + (i + 0.5) * res, c.y() - size / 2 + (j + 0.5) * res,
                           c.z() - size / 2 + (k + 0.5) * res);
  }
  return occupancy;
}

}  // namespace slipnav::maps::io
