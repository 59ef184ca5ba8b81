// Cairo pictures of the terrain map and a plan.

#include "render_png.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <cairo.h>

#include "slipnav/slip/conventions.h"

namespace slipnav::app {
namespace {

constexpr double kMargin = 40.0, kPlotH = 230.0, kLegendH = 34.0;

struct Layout {
  double scale, x0, y0, top_h, total_h;
};

Layout MakeLayout(const maps::TerrainMap& map, const PictureOptions& o) {
  Layout l;
  const Eigen::Vector2d lo = map.min_xy(), hi = map.max_xy();
  const double w = std::max(hi.x() - lo.x(), 1e-6), h = std::max(hi.y() - lo.y(), 1e-6);
  l.scale = (o.width_px - 2 * kMargin) / w;
  l.top_h = h * l.scale;
  l.x0 = kMargin - lo.x() * l.scale;
  l.y0 = kMargin + 20.0 + hi.y() * l.scale;  // y up in the world, down in the image
  l.total_h = kMargin + 20.0 + l.top_h + kLegendH + (o.path ? kPlotH : 0.0) + kMargin;
  return l;
}

// A world point's pixel: y up in the world, down in the image.
std::pair<double, double> ToPixel(const Layout& l, double x, double y) { return {l.x0 + x * l.scale, l.y0 - y * l.scale}; }

void SetColour(cairo_t* cr, const Rgb& c, double a = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, a); }

void Text(cairo_t* cr, double x, double y, const std::string& s, double size = 13.0) {
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

}  // namespace

double MetricGridStep(double extent_m) {
  const double raw = std::max(extent_m, 1e-6) / 8.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0})
    if (m * decade >= raw) return m * decade;
  return 10.0 * decade;
}

void WorldToPixel(const maps::TerrainMap& map, const PictureOptions& o, double x, double y, double* px, double* py) {
  const Layout l = MakeLayout(map, o);
  *px = l.x0 + x * l.scale;
  *py = l.y0 - y * l.scale;
}

namespace {

// Surfaces, lowest first so that upper ones cover them (as SurfaceAt picks the highest).
void DrawSurfaces(cairo_t* cr, const maps::TerrainMap& map, const Layout& l) {
  std::vector<int> order(map.surfaces().size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto mean_z = [&](int i) {
    double z = 0;
    for (const auto& p : map.surfaces()[i].boundary_W) z += p.z();
    return z / static_cast<double>(map.surfaces()[i].boundary_W.size());
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return mean_z(a) < mean_z(b); });
  for (int i : order) {
    const maps::PlanarSurface& s = map.surfaces()[i];
    if (s.n_W.z() < map.index_options().min_normal_z && s.traversable) continue;
    if (s.n_W.z() < 0.2) continue;  // vertical: no area seen from above
    cairo_new_path(cr);
    for (const auto& p : s.boundary_W) {
      const auto [px, py] = ToPixel(l, p.x(), p.y());
      cairo_line_to(cr, px, py);
    }
    cairo_close_path(cr);
    SetColour(cr, SlopeColour(s.InclinationRad(), s.traversable));
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0.3, 0.3, 0.3, 0.6);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
  }
}

// A metric grid over the top view every 1, 2 or 5 × 10^k m (eight lines or so across the map),
// its coordinates in the margins: what a user reads --start and --goal off. Lines on pixel centres.
void DrawGrid(cairo_t* cr, const maps::TerrainMap& map, const Layout& l) {
  const Eigen::Vector2d lo = map.min_xy(), hi = map.max_xy();
  const double step = MetricGridStep(std::max(hi.x() - lo.x(), hi.y() - lo.y()));
  const auto [left, top] = ToPixel(l, lo.x(), hi.y());
  const auto [right, bottom] = ToPixel(l, hi.x(), lo.y());
  cairo_set_line_width(cr, 1.0);
  // One grid line from (x0, y0) to (x1, y1) [px] and its coordinate `value` [m], its label's
  // right or centre end at (lx, ly).
  auto line = [&](double x0, double y0, double x1, double y1, double value, double lx, double ly, bool centred) {
    SetColour(cr, kGridColour);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
    char label[32];
    std::snprintf(label, sizeof label, "%g", std::abs(value) < 1e-9 ? 0.0 : value);
    const double width = 6.0 * static_cast<double>(std::strlen(label));
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    Text(cr, lx - (centred ? 0.5 : 1.0) * width, ly, label, 11.0);
  };
  for (double x = std::ceil(lo.x() / step) * step; x <= hi.x(); x += step) {
    const double px = std::round(ToPixel(l, x, 0.0).first) + 0.5;
    line(px, top, px, bottom, x, px, top - 5.0, true);
  }
  for (double y = std::ceil(lo.y() / step) * step; y <= hi.y(); y += step) {
    const double py = std::round(ToPixel(l, 0.0, y).second) + 0.5;
    line(left, py, right, py, y, left - 6.0, py + 4.0, false);
  }
  Text(cr, right + 4.0, top - 5.0, "m", 11.0);
}

// Edges: convex red, concave blue, step black.
void DrawEdges(cairo_t* cr, const maps::TerrainMap& map, const Layout& l) {
  cairo_set_line_width(cr, 2.0);
  for (const maps::Edge& e : map.edges()) {
    if (e.shape == maps::EdgeShape::kConvex) cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
    else if (e.shape == maps::EdgeShape::kConcave) cairo_set_source_rgb(cr, 0.1, 0.25, 0.8);
    else cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    const auto [ax, ay] = ToPixel(l, e.a_W.x(), e.a_W.y());
    const auto [bx, by] = ToPixel(l, e.b_W.x(), e.b_W.y());
    cairo_move_to(cr, ax, ay);
    cairo_line_to(cr, bx, by);
    cairo_stroke(cr);
  }
}

// The path, coloured by Isg; start and goal.
void DrawPath(cairo_t* cr, const PictureOptions& o, const Layout& l) {
  if (o.path && o.path->size() > 1) {
    cairo_set_line_width(cr, 4.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (size_t i = 0; i + 1 < o.path->size(); ++i) {
      const auto& a = (*o.path)[i];
      const auto& b = (*o.path)[i + 1];
      SetColour(cr, IsgColour(std::min(a.verdict.isg, b.verdict.isg)));
      const auto [ax, ay] = ToPixel(l, a.pose.x, a.pose.y);
      const auto [bx, by] = ToPixel(l, b.pose.x, b.pose.y);
      cairo_move_to(cr, ax, ay);
      cairo_line_to(cr, bx, by);
      cairo_stroke(cr);
    }
  }
  auto marker = [&](const planner::Pose2& p, bool is_goal) {
    const auto [px, py] = ToPixel(l, p.x, p.y);
    cairo_set_line_width(cr, 2.5);
    cairo_new_path(cr);  // no segment from the last text's end
    cairo_arc(cr, px, py, 9.0, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_stroke(cr);
    // heading tick
    cairo_move_to(cr, px, py);
    cairo_line_to(cr, px + 16.0 * std::cos(p.yaw_rad), py - 16.0 * std::sin(p.yaw_rad));
    cairo_stroke(cr);
    Text(cr, px + 12, py - 12, is_goal ? "goal" : "start", 13);
  };
  if (o.start) marker(*o.start, false);
  if (o.goal) marker(*o.goal, true);
}

// Legend: slope colours and edge kinds.
void DrawLegend(cairo_t* cr, const maps::TerrainMap& map, const Layout& l) {
  const double ly = l.y0 + (map.min_xy().y() * -l.scale) + 24.0;
  double lx = kMargin;
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, lx, ly + 4, "slope:", 12);
  lx += 45;
  for (int deg = 0; deg <= 35; deg += 5) {
    SetColour(cr, SlopeColour(slip::DegToRad(deg), true));
    cairo_rectangle(cr, lx, ly - 8, 26, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, lx + 2, ly + 20, std::to_string(deg) + (deg == 35 ? "+" : ""), 10);
    lx += 28;
  }
  lx += 20;
  const struct {
    double r, g, b;
    const char* name;
  } kinds[] = {{0.8, 0.1, 0.1, "convex edge"}, {0.1, 0.25, 0.8, "concave edge"}, {0.05, 0.05, 0.05, "step"}};
  for (const auto& k : kinds) {
    cairo_set_source_rgb(cr, k.r, k.g, k.b);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, lx, ly);
    cairo_line_to(cr, lx + 24, ly);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, lx + 28, ly + 4, k.name, 12);
    lx += 120;
  }
}

// Isg against distance, with the threshold.
void DrawIsgPlot(cairo_t* cr, const maps::TerrainMap& map, const PictureOptions& o, const Layout& l) {
  if (o.path && !o.path->empty()) {
    const double px0 = kMargin + 30, pw = o.width_px - 2 * kMargin - 30;
    const double py0 = l.y0 + (map.min_xy().y() * -l.scale) + kLegendH + 30, ph = kPlotH - 70;
    const double dmax = std::max(o.path->back().distance_m, 1e-6);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, px0, py0, pw, ph);
    cairo_stroke(cr);
    for (double v : {0.0, 0.2, 0.5, 1.0}) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.1f", v);
      Text(cr, px0 - 28, py0 + ph - v * ph + 4, buf, 11);
    }
    Text(cr, px0, py0 + ph + 18, "distance along the path [m]: 0", 11);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", dmax);
    Text(cr, px0 + pw - 30, py0 + ph + 18, buf, 11);
    Text(cr, px0 + 4, py0 - 6, "Isg along the path (dashed: the threshold)", 12);
    cairo_set_source_rgb(cr, 0.85, 0.1, 0.05);
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, px0, py0 + ph - o.threshold * ph);
    cairo_line_to(cr, px0 + pw, py0 + ph - o.threshold * ph);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_line_width(cr, 2.0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    for (size_t i = 0; i < o.path->size(); ++i) {
      const auto& s = (*o.path)[i];
      const double x = px0 + s.distance_m / dmax * pw, y = py0 + ph - std::clamp(s.verdict.isg, 0.0, 1.0) * ph;
      if (i == 0) cairo_move_to(cr, x, y);
      else cairo_line_to(cr, x, y);
    }
    cairo_stroke(cr);
  }
}

}  // namespace

void WriteTerrainPng(const std::string& png_path, const maps::TerrainMap& map, const PictureOptions& o) {
  const Layout l = MakeLayout(map, o);
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, o.width_px, static_cast<int>(std::ceil(l.total_h)));
  cairo_t* cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, kMargin, 28, o.title, 15);
  DrawSurfaces(cr, map, l);
  DrawGrid(cr, map, l);
  DrawEdges(cr, map, l);
  DrawPath(cr, o, l);
  DrawLegend(cr, map, l);
  DrawIsgPlot(cr, map, o, l);
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(surf, png_path.c_str());
  cairo_surface_destroy(surf);
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(png_path + ": cannot write the PNG (" + cairo_status_to_string(st) + ")");
}

}  // namespace slipnav::app
