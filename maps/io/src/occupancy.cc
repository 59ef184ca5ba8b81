// OctoMap `.bt` files.

#include "slipnav/maps/io/occupancy.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <octomap/OcTree.h>

namespace slipnav::maps::io {
namespace {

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

}  // namespace

void WriteOccupancyBt(const std::string& path, const std::vector<Eigen::Vector3d>& occupied_W, double resolution_m) {
  if (!(resolution_m > 0.0)) throw std::runtime_error(path + ": OctoMap resolution must be > 0");
  QuietStdout quiet_all;
  octomap::OcTree tree(resolution_m);
  for (const auto& p : occupied_W) tree.updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                                    static_cast<float>(p.z())), true, true);
  tree.updateInnerOccupancy();
  tree.toMaxLikelihood();
  tree.prune();
  std::ofstream out(path, std::ios::binary);
  const bool ok = out && tree.writeBinary(out) && out.flush();
  if (!ok) throw std::runtime_error(path + ": cannot write the OctoMap");
}

std::vector<Eigen::Vector3d> ReadOccupancyBt(const std::string& path, double* resolution_m) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  octomap::OcTree tree(0.1);
  std::ifstream in(path, std::ios::binary);
  bool ok;
  {
    QuietStdout quiet;
    ok = in && tree.readBinary(in);
  }
  if (!ok) throw std::runtime_error(path + ": not a readable OctoMap .bt file");
  if (resolution_m) *resolution_m = tree.getResolution();
  std::vector<Eigen::Vector3d> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    // A pruned leaf stands for a cube of cells: list each finest cell's centre.
    const double size = it.getSize(), res = tree.getResolution();
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const octomap::point3d c = it.getCoordinate();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          out.emplace_back(c.x() - size / 2 + (i + 0.5) * res, c.y() - size / 2 + (j + 0.5) * res,
                           c.z() - size / 2 + (k + 0.5) * res);
  }
  return out;
}

}  // namespace slipnav::maps::io
