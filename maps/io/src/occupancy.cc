// OctoMap `.bt` files.

#include "slipnav/maps/io/occupancy.h"
#include "slipnav/common/errors.h"

#include <algorithm>
#include <cmath>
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

// OctoMap's tree: 16 levels below the root, cell keys offset by 2^15 along each axis.
constexpr int kTreeDepth = 16;
constexpr int kTreeMaxVal = 32768;

// A coordinate's key along one axis, as OcTree::coordToKeyChecked() gives it for the float
// coordinate updateNode() takes; false outside the tree.
bool AxisKey(double coordinate_m, double resolution_factor, std::uint64_t* key) {
  const double scaled = std::floor(resolution_factor * static_cast<double>(static_cast<float>(coordinate_m)));
  if (!(scaled >= -kTreeMaxVal && scaled < kTreeMaxVal)) return false;  // NaN too
  *key = static_cast<std::uint64_t>(static_cast<int>(scaled) + kTreeMaxVal);
  return true;
}

// The cell's path from the root: three bits a level, the child index OctoMap's computeChildIdx()
// gives (x bit 1, y bit 2, z bit 4), the root's child first. Sorted, these are the tree's
// depth-first order.
std::uint64_t CellPath(std::uint64_t kx, std::uint64_t ky, std::uint64_t kz) {
  std::uint64_t path = 0;
  for (int bit = kTreeDepth - 1; bit >= 0; --bit)
    path = (path << 3) | ((kx >> bit) & 1u) | (((ky >> bit) & 1u) << 1) | (((kz >> bit) & 1u) << 2);
  return path;
}

// The node at `depth` whose occupied cells are paths[begin, end) and the nodes below it, as
// OccupancyOcTreeBase::writeBinaryNode() writes them: two bytes of 2-bit child codes (01 an
// occupied leaf, 11 a node with children, 00 none), then each child with children, in order.
// A child whose every cell is occupied is a leaf (what prune() makes of it); `nodes` counts the
// children.
void EncodeNode(const std::vector<std::uint64_t>& paths, std::size_t begin, std::size_t end, int depth,
                std::string* out, std::size_t* nodes) {
  const int shift = 3 * (kTreeDepth - 1 - depth);
  std::size_t first[9];
  std::size_t i = begin;
  for (std::uint64_t child = 0; child < 8; ++child) {
    first[child] = i;
    while (i < end && ((paths[i] >> shift) & 7u) == child) ++i;
  }
  first[8] = end;
  const int child_depth = depth + 1;
  const std::uint64_t full = std::uint64_t{1} << (3 * (kTreeDepth - child_depth));  // cells under a child
  unsigned codes = 0;
  bool inner[8] = {};
  for (int child = 0; child < 8; ++child) {
    const std::size_t n = first[child + 1] - first[child];
    if (n == 0) continue;
    ++*nodes;
    inner[child] = child_depth < kTreeDepth && n < full;
    codes |= (inner[child] ? 3u : 2u) << (2 * child);
  }
  out->push_back(static_cast<char>(codes & 0xFFu));
  out->push_back(static_cast<char>(codes >> 8));
  for (int child = 0; child < 8; ++child)
    if (inner[child]) EncodeNode(paths, first[child], first[child + 1], child_depth, out, nodes);
}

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

std::string EncodeOccupancyBt(const OccupancyMap& occupancy) {
  if (!(occupancy.resolution_m > 0.0)) throw DataError("OctoMap resolution must be > 0");
  // The maximum-likelihood tree of the occupied cells, pruned, is the set of their cells alone:
  // every leaf is occupied at the clamping maximum, so a node is pruned to a leaf exactly when all
  // the cells below it are occupied (the root never is). Encoded from the sorted cell paths.
  const double resolution_factor = 1.0 / occupancy.resolution_m;
  std::vector<std::uint64_t> paths;
  paths.reserve(occupancy.occupied_W.size());
  for (const Eigen::Vector3d& p : occupancy.occupied_W) {
    std::uint64_t kx = 0, ky = 0, kz = 0;
    if (AxisKey(p.x(), resolution_factor, &kx) && AxisKey(p.y(), resolution_factor, &ky) &&
        AxisKey(p.z(), resolution_factor, &kz))
      paths.push_back(CellPath(kx, ky, kz));
  }
  std::sort(paths.begin(), paths.end());
  paths.erase(std::unique(paths.begin(), paths.end()), paths.end());
  std::string data;
  std::size_t nodes = 0;
  if (!paths.empty()) {
    nodes = 1;  // the root
    EncodeNode(paths, 0, paths.size(), 0, &data, &nodes);
  }
  // The header as AbstractOccupancyOcTree::writeBinaryConst() writes it.
  std::ostringstream header;
  header << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
         << "id OcTree" << std::endl
         << "size " << nodes << std::endl
         << "res " << occupancy.resolution_m << std::endl
         << "data" << std::endl;
  return header.str() + data;
}

void WriteOccupancyBt(const std::string& path, const OccupancyMap& occupancy) {
  if (!(occupancy.resolution_m > 0.0)) throw DataError(path + ": OctoMap resolution must be > 0");
  std::string bytes = EncodeOccupancyBt(occupancy);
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
