// Analytic scenes with exact ground truth.

#include "slipnav/maps/sim/scenes.h"

#include <cmath>
#include <stdexcept>

namespace slipnav::maps {
namespace {

// Plane with normal n through point p: d = −n·p.
double OffsetThrough(const Eigen::Vector3d& n, const Eigen::Vector3d& p) { return -n.dot(p); }

// Clips a convex XY polygon to the half-plane side·(a·x + b·y + c) ≥ 0 (Sutherland–Hodgman, one line).
std::vector<Eigen::Vector2d> Clip(const std::vector<Eigen::Vector2d>& poly, double a, double b, double c) {
  std::vector<Eigen::Vector2d> out;
  auto f = [&](const Eigen::Vector2d& p) { return a * p.x() + b * p.y() + c; };
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    const double fp = f(p), fq = f(q);
    if (fp >= 0) out.push_back(p);
    if ((fp >= 0) != (fq >= 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  return out;
}

PlanarSurface Surface(const Eigen::Vector3d& n, double d, const std::vector<Eigen::Vector2d>& poly_xy, double mu) {
  PlanarSurface s;
  s.n_W = n;
  s.offset_m = d;
  s.mu_s = mu;
  double area_xy = 0.0;
  for (size_t i = 0; i < poly_xy.size(); ++i) {
    const Eigen::Vector2d& p = poly_xy[i];
    const Eigen::Vector2d& q = poly_xy[(i + 1) % poly_xy.size()];
    area_xy += 0.5 * (p.x() * q.y() - q.x() * p.y());
    s.boundary_W.emplace_back(p.x(), p.y(), s.HeightAt(p.x(), p.y()));
  }
  s.area_m2 = std::abs(area_xy) / n.z();
  return s;
}

// Shape of the edge from S1 to S2 along the horizontal direction u (slip-model.md §6.3: Δσ > 0 is concave).
EdgeShape ShapeAcross(const Eigen::Vector3d& n1, const Eigen::Vector3d& n2, const Eigen::Vector2d& u) {
  const double sigma1 = -(n1.x() * u.x() + n1.y() * u.y()) / n1.z();
  const double sigma2 = -(n2.x() * u.x() + n2.y() * u.y()) / n2.z();
  return sigma2 - sigma1 > 0 ? EdgeShape::kConcave : EdgeShape::kConvex;
}

}  // namespace

TerrainMap MakeTwoPlaneScene(const TwoPlaneScene& sc) {
  const Eigen::Vector3d n1 = slip::NormalInWorld(sc.s1), n2 = slip::NormalInWorld(sc.s2);
  const double L = sc.half_length_m, Wd = sc.half_width_m;
  const std::vector<Eigen::Vector2d> rect = {{-L, -Wd}, {L, -Wd}, {L, Wd}, {-L, Wd}};
  // S1 passes through the origin; S2 meets it on the line x = 0 (front) or y = 0 (lateral) at the
  // scene's centre, lowered by step_m there.
  const double d1 = 0.0;
  const double d2 = OffsetThrough(n2, Eigen::Vector3d(0.0, 0.0, -sc.step_m));
  // Dividing line in XY. With a step: the line x = 0 or y = 0 itself. Without: the projection of the
  // planes' intersection, (n1 − n2)·(x, y) + (d1 − d2)/… from z1(x, y) = z2(x, y).
  double a, b, c;
  if (sc.step_m != 0.0) {
    a = sc.lateral ? 0.0 : 1.0;
    b = sc.lateral ? -1.0 : 0.0;
    c = 0.0;
  } else {
    // z_i = −(n_ix x + n_iy y + d_i)/n_iz; z2 − z1 = a x + b y + c.
    a = n1.x() / n1.z() - n2.x() / n2.z();
    b = n1.y() / n1.z() - n2.y() / n2.z();
    c = d1 / n1.z() - d2 / n2.z();
    if (std::hypot(a, b) < 1e-12) throw std::invalid_argument("two-plane scene: the planes are parallel");
  }
  // Orient the line so that f ≥ 0 is S2's side: S2 lies ahead (+x) or to the right (−y).
  const Eigen::Vector2d probe = sc.lateral ? Eigen::Vector2d(0.0, -1.0) : Eigen::Vector2d(1.0, 0.0);
  if (a * probe.x() + b * probe.y() + c < 0.0) { a = -a; b = -b; c = -c; }
  const std::vector<Eigen::Vector2d> poly2 = Clip(rect, a, b, c), poly1 = Clip(rect, -a, -b, -c);
  if (poly1.size() < 3 || poly2.size() < 3)
    throw std::invalid_argument("two-plane scene: the planes do not cross inside the rectangle");
  std::vector<PlanarSurface> surfaces = {Surface(n1, d1, poly1, sc.mu_s1), Surface(n2, d2, poly2, sc.mu_s2)};
  // The edge: the dividing line clipped to the rectangle (the two points where it meets its border).
  std::vector<Eigen::Vector2d> ends;
  for (const auto& p : poly2) {
    if (std::abs(a * p.x() + b * p.y() + c) <= 1e-9 * (1.0 + L + Wd)) ends.push_back(p);
  }
  if (ends.size() < 2) throw std::invalid_argument("two-plane scene: degenerate edge");
  Edge e;
  e.surface1 = 0;
  e.surface2 = 1;
  e.a_W = {ends[0].x(), ends[0].y(), surfaces[0].HeightAt(ends[0].x(), ends[0].y())};
  e.b_W = {ends[1].x(), ends[1].y(), surfaces[0].HeightAt(ends[1].x(), ends[1].y())};
  e.dihedral_rad = std::acos(std::clamp(n1.dot(n2), -1.0, 1.0));
  e.step_height_m = std::abs(sc.step_m);
  e.shape = sc.step_m != 0.0 ? EdgeShape::kStep
                             : ShapeAcross(n1, n2, Eigen::Vector2d(a, b).normalized());
  TerrainMap map(std::move(surfaces), {e}, {SurfacePair{0, 1, 0}}, sc.index);
  return map;
}

TwoPlaneScene Tab4Scene(char which) {
  auto att = [](double pitch_deg, double roll_deg) {
    return slip::Attitude{slip::DegToRad(roll_deg), slip::DegToRad(pitch_deg)};
  };
  TwoPlaneScene s;
  switch (which) {
    case 'A':  // frontal ascent: φs1 −5.00, αs1 0, φs2 9.67, αs2 −2.58, μs 1.0 / 0.2
      s.s1 = att(-5.00, 0.0);
      s.s2 = att(9.67, -2.58);
      s.mu_s1 = 1.0;
      s.mu_s2 = 0.2;
      break;
    case 'B':  // lateral descent: φs1 7.7, αs1 0, φs2 7.50, αs2 −4.33, μs 0.4 / 0.4
      s.s1 = att(7.7, 0.0);
      s.s2 = att(7.50, -4.33);
      s.mu_s1 = s.mu_s2 = 0.4;
      s.lateral = true;
      break;
    case 'C':  // lateral trench: both φ 0, α 10; parallel planes with a step
      s.s1 = att(0.0, 10.0);
      s.s2 = att(0.0, 10.0);
      s.mu_s1 = s.mu_s2 = 0.4;
      s.lateral = true;
      s.step_m = 0.10;
      break;
    default:
      throw std::invalid_argument(std::string("Tab. 4 has obstacles A, B and C, not '") + which + "'");
  }
  return s;
}

TerrainMap MakeRampScene(double slope_rad, double length_m, double mu_s, IndexOptions index) {
  if (!(slope_rad > 0.0 && slope_rad < slip::kPi / 2) || !(length_m > 0.0))
    throw std::invalid_argument("ramp scene: slope must be in (0, 90) deg and length > 0");
  const double Wd = 2.0, before = 3.0, after = 3.0;
  const double top = length_m * std::tan(slope_rad);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // Ramp rising along +x: z = x·tan(slope) → normal (−sin, 0, cos).
  const Eigen::Vector3d n_ramp(-std::sin(slope_rad), 0.0, std::cos(slope_rad));
  std::vector<PlanarSurface> s = {
      Surface(up, 0.0, {{-before, -Wd}, {0.0, -Wd}, {0.0, Wd}, {-before, Wd}}, mu_s),
      Surface(n_ramp, 0.0, {{0.0, -Wd}, {length_m, -Wd}, {length_m, Wd}, {0.0, Wd}}, mu_s),
      Surface(up, -top, {{length_m, -Wd}, {length_m + after, -Wd}, {length_m + after, Wd}, {length_m, Wd}}, mu_s)};
  Edge foot{{0.0, -Wd, 0.0}, {0.0, Wd, 0.0}, 0, 1, slope_rad, EdgeShape::kConcave, 0.0};
  Edge crest{{length_m, -Wd, top}, {length_m, Wd, top}, 1, 2, slope_rad, EdgeShape::kConvex, 0.0};
  return TerrainMap(std::move(s), {foot, crest}, {SurfacePair{0, 1, 0}, SurfacePair{1, 2, 1}}, index);
}

TerrainMap MakeTwoRampScene(const TwoRampScene& sc) {
  const double h = sc.height_m, W = sc.half_width_m, margin = 3.0;
  const double Lg = h / std::tan(sc.gentle_rad), Ls = h / std::tan(sc.steep_rad), x0 = Lg - Ls;
  if (!(sc.steep_rad > sc.gentle_rad && sc.gentle_rad > 0.0 && h > 0.0 && sc.steep_rad < slip::kPi / 2))
    throw std::invalid_argument("two-ramp scene: need 0 < gentle < steep < 90 deg and height > 0");
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d n_gentle(-std::sin(sc.gentle_rad), 0.0, std::cos(sc.gentle_rad));
  const Eigen::Vector3d n_steep(-std::sin(sc.steep_rad), 0.0, std::cos(sc.steep_rad));
  std::vector<PlanarSurface> s = {
      // 0: ground, an L-shaped polygon (counter-clockwise)
      Surface(up, 0.0, {{-margin, -W}, {x0, -W}, {x0, 0.0}, {0.0, 0.0}, {0.0, W}, {-margin, W}}, sc.mu_s),
      // 1: gentle ramp, y > 0, from x = 0
      Surface(n_gentle, 0.0, {{0.0, 0.0}, {Lg, 0.0}, {Lg, W}, {0.0, W}}, sc.mu_s),
      // 2: steep ramp, y < 0, from x = x0
      Surface(n_steep, std::sin(sc.steep_rad) * x0, {{x0, -W}, {Lg, -W}, {Lg, 0.0}, {x0, 0.0}}, sc.mu_s),
      // 3: plateau
      Surface(up, -h, {{Lg, -W}, {Lg + margin, -W}, {Lg + margin, W}, {Lg, W}}, sc.mu_s)};
  auto z_gentle = [&](double x) { return x * std::tan(sc.gentle_rad); };
  std::vector<Edge> e = {
      {{0, 0, 0}, {0, W, 0}, 0, 1, sc.gentle_rad, EdgeShape::kConcave, 0.0},
      {{x0, -W, 0}, {x0, 0, 0}, 0, 2, sc.steep_rad, EdgeShape::kConcave, 0.0},
      {{Lg, 0, h}, {Lg, W, h}, 1, 3, sc.gentle_rad, EdgeShape::kConvex, 0.0},
      {{Lg, -W, h}, {Lg, 0, h}, 2, 3, sc.steep_rad, EdgeShape::kConvex, 0.0},
      {{0, 0, 0}, {x0, 0, z_gentle(x0)}, 0, 1, sc.gentle_rad, EdgeShape::kStep, z_gentle(x0)},
      {{x0, 0, z_gentle(x0)}, {Lg, 0, h}, 2, 1, sc.steep_rad - sc.gentle_rad, EdgeShape::kStep, z_gentle(x0)}};
  std::vector<SurfacePair> pairs = {{0, 1, 0}, {0, 2, 1}, {1, 3, 2}, {2, 3, 3}};
  return TerrainMap(std::move(s), std::move(e), std::move(pairs), sc.index);
}

}  // namespace slipnav::maps
