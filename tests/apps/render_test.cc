// The pictures: drawn where the map and the path are, in the colours the legend promises. The PNG
// is read back with Cairo and sampled at world points mapped to pixels.

#include <gtest/gtest.h>

#include <cairo.h>
#include <filesystem>

#include "render_png.h"
#include "slipnav/maps/sim/scenes.h"

namespace slipnav::app {
namespace {

struct Png {
  cairo_surface_t* s;
  explicit Png(const std::string& path) : s(cairo_image_surface_create_from_png(path.c_str())) {}
  ~Png() { cairo_surface_destroy(s); }
  Rgb At(double px, double py) const {
    const unsigned char* d = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    const auto* p = reinterpret_cast<const std::uint32_t*>(d + static_cast<int>(py) * stride) + static_cast<int>(px);
    return {((*p >> 16) & 0xff) / 255.0, ((*p >> 8) & 0xff) / 255.0, (*p & 0xff) / 255.0};
  }
};

void ExpectColour(const Rgb& got, const Rgb& want) {
  EXPECT_NEAR(got.r, want.r, 2.0 / 255);
  EXPECT_NEAR(got.g, want.g, 2.0 / 255);
  EXPECT_NEAR(got.b, want.b, 2.0 / 255);
}

TEST(Picture, TerrainBySlopeAndThePathByIsg) {
  const double slope = slip::DegToRad(12.0);
  const maps::TerrainMap map = maps::MakeRampScene(slope, 2.0);  // level, 12° ramp x ∈ [0, 2], plateau
  std::vector<planner::PathState> path;
  for (int i = 0; i <= 100; ++i) {
    planner::PathState s;
    s.pose = {-2.5 + 6.0 * i / 100.0, -1.0, 0.0};
    s.verdict.isg = i < 50 ? 1.0 : 0.3;  // two halves of distinct colours
    s.distance_m = 6.0 * i / 100.0;
    path.push_back(s);
  }
  PictureOptions o;
  o.title = "test";
  o.path = &path;
  o.start = &path.front().pose;
  o.goal = &path.back().pose;
  const std::string file = (std::filesystem::temp_directory_path() / "slipnav_render_test.png").string();
  WriteTerrainPng(file, map, o);
  const Png png(file);
  ASSERT_EQ(cairo_surface_status(png.s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png.s), 1000);
  double px, py;
  WorldToPixel(map, o, -2.0, 1.0, &px, &py);  // level ground, off the path
  ExpectColour(png.At(px, py), SlopeColour(0.0, true));
  WorldToPixel(map, o, 1.0, 1.0, &px, &py);  // on the ramp
  ExpectColour(png.At(px, py), SlopeColour(slope, true));
  WorldToPixel(map, o, -1.5, -1.0, &px, &py);  // on the first half of the path
  ExpectColour(png.At(px, py), IsgColour(1.0));
  WorldToPixel(map, o, 2.5, -1.0, &px, &py);  // on the second half
  ExpectColour(png.At(px, py), IsgColour(0.3));
  // The colour scales: level pale, steep dark; Isg 0 red, 1 green.
  EXPECT_GT(SlopeColour(0.0, true).g, SlopeColour(slip::DegToRad(30.0), true).g + 0.3);
  EXPECT_GT(IsgColour(0.0).r, 0.8);
  EXPECT_LT(IsgColour(0.0).g, 0.2);
  EXPECT_GT(IsgColour(1.0).g, 0.8);
  EXPECT_LT(IsgColour(1.0).r, 0.2);
  std::filesystem::remove(file);
}

TEST(Picture, AnUnwritablePathIsAClearError) {
  const maps::TerrainMap map = maps::MakeRampScene(0.2, 2.0);
  EXPECT_THROW(WriteTerrainPng("/nonexistent/dir/x.png", map, {}), std::runtime_error);
}

}  // namespace
}  // namespace slipnav::app
