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
  WorldToPixel(map, o, -2.3, 1.3, &px, &py);  // level ground, off the path and the grid
  ExpectColour(png.At(px, py), SlopeColour(0.0, true));
  WorldToPixel(map, o, 1.3, 1.3, &px, &py);  // on the ramp
  ExpectColour(png.At(px, py), SlopeColour(slope, true));
  WorldToPixel(map, o, -1.7, -1.0, &px, &py);  // on the first half of the path
  ExpectColour(png.At(px, py), IsgColour(1.0));
  WorldToPixel(map, o, 2.3, -1.0, &px, &py);  // on the second half
  ExpectColour(png.At(px, py), IsgColour(0.3));
  // The colour scales: level pale, steep dark; Isg 0 red, 1 green.
  EXPECT_GT(SlopeColour(0.0, true).g, SlopeColour(slip::DegToRad(30.0), true).g + 0.3);
  EXPECT_GT(IsgColour(0.0).r, 0.8);
  EXPECT_LT(IsgColour(0.0).g, 0.2);
  EXPECT_GT(IsgColour(1.0).g, 0.8);
  EXPECT_LT(IsgColour(1.0).r, 0.2);
  std::filesystem::remove(file);
}

TEST(Picture, MetricGridAtRoundCoordinates) {
  // Spacing: 1, 2 or 5 × 10^k m, eight lines or so across.
  EXPECT_DOUBLE_EQ(MetricGridStep(8.5), 2.0);
  EXPECT_DOUBLE_EQ(MetricGridStep(40.0), 5.0);
  EXPECT_DOUBLE_EQ(MetricGridStep(0.7), 0.1);
  EXPECT_DOUBLE_EQ(MetricGridStep(150.0), 20.0);
  const maps::TerrainMap map = maps::MakeRampScene(slip::DegToRad(12.0), 2.0);
  const double step = MetricGridStep(std::max(map.max_xy().x() - map.min_xy().x(), map.max_xy().y() - map.min_xy().y()));
  PictureOptions o;
  const std::string file = (std::filesystem::temp_directory_path() / "slipnav_grid_test.png").string();
  WriteTerrainPng(file, map, o);
  const Png png(file);
  // Halfway between two horizontal grid lines, on the level ground (x < 0; the ramp's foot, an
  // edge drawn over the grid, is at x = 0): the second vertical line from the left is there, and the
  // ground colour three pixels beside it.
  const double y_mid = (std::floor(0.5 * (map.min_xy().y() + map.max_xy().y()) / step) + 0.5) * step;
  const double x_line = (std::ceil(map.min_xy().x() / step) + 1.0) * step;
  ASSERT_LT(x_line, 0.0);
  double px, py;
  WorldToPixel(map, o, x_line, y_mid, &px, &py);
  ExpectColour(png.At(std::round(px), py), kGridColour);
  ExpectColour(png.At(std::round(px) - 3, py), SlopeColour(0.0, true));
  // ... and the line through y = 0, halfway between two vertical ones on the level ground.
  WorldToPixel(map, o, x_line - 0.5 * step, 0.0, &px, &py);
  ExpectColour(png.At(px, std::round(py)), kGridColour);
  std::filesystem::remove(file);
}

TEST(Picture, AnUnwritablePathIsAClearError) {
  const maps::TerrainMap map = maps::MakeRampScene(0.2, 2.0);
  EXPECT_THROW(WriteTerrainPng("/nonexistent/dir/x.png", map, {}), std::runtime_error);
}

}  // namespace
}  // namespace slipnav::app
