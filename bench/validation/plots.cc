// Cairo drawing: small, dependency-light line and scatter plots.

#include "plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <cairo.h>

namespace slipnav::validation {
namespace {

struct Rgb {
  double r, g, b;
};
const Rgb kColours[] = {{0.12, 0.47, 0.71}, {0.85, 0.37, 0.01}, {0.17, 0.63, 0.17},
                        {0.58, 0.40, 0.74}, {0.84, 0.15, 0.16}, {0.55, 0.34, 0.29}};

struct Axes {
  double x0, y0, w, h;          // pixel box
  double xmin, xmax, ymin, ymax;
  double X(double v) const { return x0 + (v - xmin) / (xmax - xmin) * w; }
  double Y(double v) const { return y0 + h - (v - ymin) / (ymax - ymin) * h; }
};

void Text(cairo_t* cr, double x, double y, const std::string& s, double size = 12) {
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

void Frame(cairo_t* cr, const Axes& a, const std::string& xlabel, const std::string& ylabel) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, a.x0, a.y0, a.w, a.h);
  cairo_stroke(cr);
  char b[32];
  for (int i = 0; i <= 4; ++i) {
    const double vx = a.xmin + (a.xmax - a.xmin) * i / 4, vy = a.ymin + (a.ymax - a.ymin) * i / 4;
    std::snprintf(b, sizeof b, "%.3g", vx);
    Text(cr, a.X(vx) - 10, a.y0 + a.h + 15, b, 10);
    std::snprintf(b, sizeof b, "%.3g", vy);
    Text(cr, a.x0 - 38, a.Y(vy) + 4, b, 10);
  }
  Text(cr, a.x0 + a.w / 2 - 30, a.y0 + a.h + 32, xlabel);
  Text(cr, a.x0 - 40, a.y0 - 8, ylabel);
}

}  // namespace

void PlotRun(const RunResult& r, const std::string& png) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 900, 620);
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const auto& smp = r.sim.samples;
  const double tmax = smp.empty() ? 1.0 : std::max(1.0, smp.back().t);
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, 60, 22, r.protocol.id + ": " + r.protocol.description, 13);
  // Top: Isg of each variant.
  Axes top{70, 50, 800, 230, 0, tmax, 0, 1};
  Frame(cr, top, "time [s]", "Isg");
  const auto variants = Variants();
  for (size_t v = 0; v < r.variants.size(); ++v) {
    cairo_set_source_rgb(cr, kColours[v].r, kColours[v].g, kColours[v].b);
    cairo_set_line_width(cr, 1.5);
    bool pen = false;
    for (size_t i = 0; i < smp.size(); ++i) {
      const auto& res = r.variants[v].results[i];
      if (!res.ok()) { pen = false; continue; }
      const double x = top.X(smp[i].t), y = top.Y(*res.Isg);
      if (pen) cairo_line_to(cr, x, y); else cairo_move_to(cr, x, y);
      pen = true;
    }
    cairo_stroke(cr);
    Text(cr, 600, 70 + 16 * static_cast<double>(v), variants[v].name, 11);
  }
  // Bottom: the engine's sliding speed, and the 60 mm/s onset line.
  double vmax = 0.1;
  for (const auto& m : smp) vmax = std::max(vmax, std::min(m.max_slide_mps, 1.0));
  Axes bot{70, 350, 800, 220, 0, tmax, 0, vmax};
  Frame(cr, bot, "time [s]", "wheel sliding speed [m/s]");
  cairo_set_source_rgb(cr, 0.8, 0, 0);
  cairo_set_line_width(cr, 1.5);
  for (size_t i = 0; i < smp.size(); ++i) {
    const double x = bot.X(smp[i].t), y = bot.Y(std::min(smp[i].max_slide_mps, vmax));
    if (i) cairo_line_to(cr, x, y); else cairo_move_to(cr, x, y);
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
  const double dash[] = {4.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, bot.X(0), bot.Y(r.protocol.experiment.slide_speed_mps));
  cairo_line_to(cr, bot.X(tmax), bot.Y(r.protocol.experiment.slide_speed_mps));
  cairo_stroke(cr);
  cairo_surface_write_to_png(s, png.c_str());
  cairo_destroy(cr);
  cairo_surface_destroy(s);
}

void PlotOnsetScatter(const std::vector<RunResult>& runs, const std::string& png) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 700, 700);
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  double hi = 10.0;
  for (const auto& r : runs)
    if (r.sim_onset_deg) hi = std::max(hi, *r.sim_onset_deg + 5);
  Axes a{80, 60, 580, 560, 0, hi, 0, hi};
  Frame(cr, a, "simulated onset [deg turned]", "predicted onset [deg turned]");
  cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
  cairo_move_to(cr, a.X(0), a.Y(0));
  cairo_line_to(cr, a.X(hi), a.Y(hi));
  cairo_stroke(cr);
  const auto variants = Variants();
  for (size_t v = 0; v < variants.size(); ++v) {
    cairo_set_source_rgb(cr, kColours[v].r, kColours[v].g, kColours[v].b);
    for (const auto& r : runs) {
      if (!r.sim_onset_deg || !r.variants[v].onset_deg) continue;
      cairo_arc(cr, a.X(*r.sim_onset_deg), a.Y(*r.variants[v].onset_deg), 3.5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
    Text(cr, 100, 85 + 16 * static_cast<double>(v), variants[v].name, 11);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, 80, 30, "Onset of slip: slip core (Isg = 0) vs MuJoCo (a wheel slides > 60 mm/s)", 13);
  cairo_surface_write_to_png(s, png.c_str());
  cairo_destroy(cr);
  cairo_surface_destroy(s);
}

}  // namespace slipnav::validation
