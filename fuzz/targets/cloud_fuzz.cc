// Fuzz target of one cloud reader (SLIPNAV_FUZZ_FORMAT: pcd, ply, text, bag, mcap or sqlite3): any bytes are
// either a cloud that keeps the reader's promises or an InputError; never a crash, a leak, a hang,
// an unbounded allocation or a NaN.

#include <cmath>
#include <cstdint>

#include "fuzz_support.h"
#include "slipnav/perception/cloud.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipnav;
  const std::string path = fuzz::InputFile(data, size, "." SLIPNAV_FUZZ_FORMAT);
  perception::ReadOptions options;
  options.format = SLIPNAV_FUZZ_FORMAT;
  options.topic = "/points";
  perception::ReadReport report;
  try {
    const perception::Cloud cloud = perception::ReadCloud(path, options, &report);
    fuzz::Require(!cloud.points.empty(), "a cloud is returned only with points");
    fuzz::Require(cloud.mu_s.empty() || cloud.mu_s.size() == cloud.points.size(), "one mu_s per point");
    for (const auto& p : cloud.points) {
      fuzz::Require(p.allFinite(), "points are finite");
      fuzz::Require(p.cwiseAbs().maxCoeff() <= options.max_abs_coordinate_m, "coordinates within the bound");
      fuzz::Require(!(p.x() == 0.0f && p.y() == 0.0f && p.z() == 0.0f), "(0, 0, 0) is dropped");
    }
    for (float mu : cloud.mu_s) fuzz::Require(std::isfinite(mu), "mu_s is finite");
    fuzz::Require(report.points_in_file >= static_cast<std::int64_t>(cloud.points.size()), "report counts the points");
  } catch (const perception::InputError&) {
    // a clear refusal: what the reader promises for bad input
  }
  return 0;
}
