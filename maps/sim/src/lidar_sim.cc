// LiDAR simulation over analytic terrain, and the catalogue of generated scenes.

#include "slipnav/maps/sim/lidar_sim.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include "slipnav/maps/sim/scenes.h"

namespace slipnav::maps {
namespace {

// SplitMix64: a small, fully specified generator, so that scenes are the same on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Normal() {  // Box–Muller, one deviate per call
    const double u1 = 1.0 - Uniform(), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * slip::kPi * u2);
  }

 private:
  std::uint64_t s_;
};

// A surface polygon prepared for ray tests: the plane, and the polygon projected on the two axes
// that the normal's largest component leaves.
struct Face {
  Eigen::Vector3d n;
  double d;
  int u, v;
  std::vector<Eigen::Vector2d> poly;
  Eigen::Vector3d lo, hi;
};

Face Prepare(const PlanarSurface& s) {
  Face f;
  f.n = s.n_W;
  f.d = s.offset_m;
  int k;
  s.n_W.cwiseAbs().maxCoeff(&k);
  f.u = (k + 1) % 3;
  f.v = (k + 2) % 3;
  f.lo = f.hi = s.boundary_W.front();
  for (const auto& p : s.boundary_W) {
    f.poly.emplace_back(p[f.u], p[f.v]);
    f.lo = f.lo.cwiseMin(p);
    f.hi = f.hi.cwiseMax(p);
  }
  return f;
}

bool Inside(const std::vector<Eigen::Vector2d>& poly, double x, double y) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    if ((poly[i].y() > y) != (poly[j].y() > y) &&
        x < (poly[j].x() - poly[i].x()) * (y - poly[i].y()) / (poly[j].y() - poly[i].y()) + poly[i].x())
      in = !in;
  }
  return in;
}

// Nearest hit of the ray o + t·dir (|dir| = 1) in (t_min, t_max), or −1.
int Cast(const std::vector<Face>& faces, const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double t_min,
         double t_max, double* t_hit) {
  int best = -1;
  double best_t = t_max;
  for (size_t i = 0; i < faces.size(); ++i) {
    const Face& f = faces[i];
    const double den = f.n.dot(dir);
    if (std::abs(den) < 1e-12) continue;
    const double t = -(f.n.dot(o) + f.d) / den;
    if (!(t > t_min && t < best_t)) continue;
    const Eigen::Vector3d p = o + t * dir;
    constexpr double kPad = 1e-9;
    if ((p.array() < f.lo.array() - kPad).any() || (p.array() > f.hi.array() + kPad).any()) continue;
    if (!Inside(f.poly, p[f.u], p[f.v])) continue;
    best = static_cast<int>(i);
    best_t = t;
  }
  *t_hit = best_t;
  return best;
}

// A vertical face (an obstacle) through the 3D points `poly`, its normal horizontal, pointing to the
// side `towards` (a horizontal direction).
PlanarSurface Riser(std::vector<Eigen::Vector3d> poly, const Eigen::Vector3d& towards, double mu) {
  PlanarSurface s;
  Eigen::Vector3d n = (poly[1] - poly[0]).cross(poly[2] - poly[0]);
  n.z() = 0.0;
  n.normalize();
  if (n.dot(towards) < 0.0) n = -n;
  s.n_W = n;
  s.offset_m = -n.dot(poly[0]);
  s.boundary_W = std::move(poly);
  s.mu_s = mu;
  s.traversable = false;
  double area = 0.0;
  for (size_t i = 1; i + 1 < s.boundary_W.size(); ++i)
    area += 0.5 * (s.boundary_W[i] - s.boundary_W[0]).cross(s.boundary_W[i + 1] - s.boundary_W[0]).norm();
  s.area_m2 = area;
  return s;
}

TerrainMap WithSurfaces(const TerrainMap& m, std::vector<PlanarSurface> extra) {
  std::vector<PlanarSurface> s = m.surfaces();
  for (auto& e : extra) s.push_back(std::move(e));
  return TerrainMap(std::move(s), m.edges(), m.pairs(), m.index_options());
}

// A profile along +Xw over y ∈ [−W, W]: consecutive segments of a length and a slope, each raised
// by `rise_m` at its start (a step with a vertical riser where rise ≠ 0).
struct Segment {
  double length_m, slope_rad, rise_m;
};

TerrainMap ProfileScene(const std::vector<Segment>& segs, double x_start, double W, double mu) {
  std::vector<PlanarSurface> surfaces, risers;
  std::vector<Edge> edges;
  std::vector<SurfacePair> pairs;
  double x = x_start, z = 0.0;
  for (size_t i = 0; i < segs.size(); ++i) {
    const Segment& sg = segs[i];
    const double z_before = z;
    z += sg.rise_m;
    const double x1 = x + sg.length_m, z1 = z + sg.length_m * std::tan(sg.slope_rad);
    PlanarSurface s;
    s.n_W = Eigen::Vector3d(-std::sin(sg.slope_rad), 0.0, std::cos(sg.slope_rad));
    s.offset_m = -s.n_W.dot(Eigen::Vector3d(x, 0.0, z));
    s.boundary_W = {{x, -W, z}, {x1, -W, z1}, {x1, W, z1}, {x, W, z}};
    s.area_m2 = 2.0 * W * sg.length_m / std::cos(sg.slope_rad);
    s.mu_s = mu;
    surfaces.push_back(s);
    if (i > 0) {
      const auto a = static_cast<SurfaceId>(i - 1), b = static_cast<SurfaceId>(i);
      Edge e;
      e.surface1 = a;
      e.surface2 = b;
      e.dihedral_rad = std::abs(sg.slope_rad - segs[i - 1].slope_rad);
      if (sg.rise_m != 0.0) {
        e.shape = EdgeShape::kStep;
        e.step_height_m = std::abs(sg.rise_m);
        const double zt = std::max(z_before, z);
        e.a_W = {x, -W, zt};
        e.b_W = {x, W, zt};
        risers.push_back(Riser({{x, -W, z_before}, {x, W, z_before}, {x, W, z}, {x, -W, z}},
                               Eigen::Vector3d(sg.rise_m > 0 ? -1.0 : 1.0, 0.0, 0.0), mu));
      } else {
        e.shape = sg.slope_rad > segs[i - 1].slope_rad ? EdgeShape::kConcave : EdgeShape::kConvex;
        e.a_W = {x, -W, z};
        e.b_W = {x, W, z};
        pairs.push_back({a, b, static_cast<EdgeId>(edges.size())});
      }
      edges.push_back(e);
    }
    x = x1;
    z = z1;
  }
  for (auto& r : risers) surfaces.push_back(std::move(r));
  return TerrainMap(std::move(surfaces), std::move(edges), std::move(pairs));
}

double Deg(double deg) { return slip::DegToRad(deg); }

// Sensors standing `height` above the ground at the given XY spots, facing +Xw.
std::vector<SensorPose> StandAt(const TerrainMap& m, const std::vector<Eigen::Vector2d>& xy, double height = 1.0) {
  std::vector<SensorPose> out;
  for (const auto& p : xy) {
    const auto z = m.HeightAt(p.x(), p.y());
    if (!z) throw std::logic_error("generated scene: a sensor stands off the terrain");
    out.push_back({Eigen::Vector3d(p.x(), p.y(), *z + height), 0.0});
  }
  return out;
}

}  // namespace

SampledCloud SampleLidar(const TerrainMap& truth, const std::vector<SensorPose>& poses, const LidarModel& model,
                         std::uint64_t seed) {
  if (model.beams < 1 || !(model.azimuth_step_rad > 0.0) || !(model.max_range_m > model.min_range_m))
    throw std::invalid_argument("LiDAR model: need beams >= 1, azimuth_step_rad > 0, max_range_m > min_range_m");
  std::vector<Face> faces;
  for (const auto& s : truth.surfaces()) faces.push_back(Prepare(s));
  Rng rng(seed);
  SampledCloud out;
  const int n_az = static_cast<int>(std::lround(2.0 * slip::kPi / model.azimuth_step_rad));
  for (const SensorPose& pose : poses) {
    for (int a = 0; a < n_az; ++a) {
      const double az = pose.yaw_rad + a * model.azimuth_step_rad;
      const double ca = std::cos(az), sa = std::sin(az);
      for (int b = 0; b < model.beams; ++b) {
        const double el = model.beams == 1 ? model.min_elevation_rad
                                           : model.min_elevation_rad + (model.max_elevation_rad - model.min_elevation_rad) *
                                                                           b / (model.beams - 1);
        const Eigen::Vector3d dir(std::cos(el) * ca, std::cos(el) * sa, std::sin(el));
        double t;
        const int hit = Cast(faces, pose.position_W, dir, model.min_range_m, model.max_range_m, &t);
        if (hit < 0) continue;
        // Both deviates are always drawn, so that one return's fate does not shift the others'.
        const double noise = rng.Normal(), draw = rng.Uniform(), where = rng.Uniform();
        double r = t + model.range_noise_m * noise;
        int label = hit;
        if (draw < model.outlier_fraction) {
          r = model.min_range_m + (t - model.min_range_m) * where;
          label = -1;
        }
        const Eigen::Vector3d p = pose.position_W + r * dir;
        out.points_W.push_back(p.cast<float>());
        out.truth_surface.push_back(label);
      }
    }
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> GeneratedSceneCatalogue() {
  return {{"tab4-a", "Tab. 4 obstacle A: frontal ascent (slip-model.md §12), mu 1.0 / 0.2"},
          {"tab4-b", "Tab. 4 obstacle B: lateral descent, mu 0.4"},
          {"tab4-c", "Tab. 4 obstacle C: lateral trench, 0.1 m step, both rolled 10 deg"},
          {"fig9-front", "Fig. 9 hinge, S2 pitched 15 deg ahead of the robot"},
          {"fig9-lateral", "Fig. 9 hinge, S2 rolled 15 deg on the robot's right"},
          {"fig9-oblique", "Fig. 9 hinge, S2 inclined 15 deg in two directions"},
          {"ramp", "level ground, a 15 deg ramp 2 m long, a plateau"},
          {"ridge", "a convex ridge: 12 deg up, 12 deg down"},
          {"valley", "a concave valley: 10 deg down, 10 deg up"},
          {"step", "level ground and a 0.12 m step up with a vertical riser"},
          {"two-ramp", "the planner's default: a gentle 8 deg and a steep 26 deg ramp to a 0.5 m plateau"}};
}

GeneratedScene MakeTerrainField(double length_m) {
  if (!(length_m >= 5.0) || !(length_m <= 1e4)) throw std::invalid_argument("terrain field: length must be in [5, 10000] m");
  const std::vector<Segment> motif = {{2.0, 0.0, 0.0},         {2.0, Deg(10.0), 0.0}, {1.5, 0.0, 0.0},
                                      {1.5, Deg(-12.0), 0.0},  {2.0, 0.0, 0.0},       {2.0, 0.0, 0.1},
                                      {1.5, Deg(-8.0), 0.0},   {1.5, Deg(8.0), 0.0},  {2.0, 0.0, -0.1}};
  std::vector<Segment> segs;
  double x = 0.0;
  for (std::size_t i = 0; x < length_m; ++i) {
    segs.push_back(motif[i % motif.size()]);
    x += segs.back().length_m;
  }
  GeneratedScene g{"field", ProfileScene(segs, 0.0, 6.0, 0.6), {}, LidarModel{}};
  std::vector<Eigen::Vector2d> spots;
  for (double sx = 1.25; sx < x; sx += 2.5) spots.emplace_back(sx, spots.size() % 2 ? 1.5 : -1.5);
  g.sensors = StandAt(g.truth, spots);
  return g;
}

GeneratedScene MakeGeneratedScene(const std::string& name) {
  GeneratedScene g{name, TerrainMap(), {}, LidarModel{}};
  const std::vector<Eigen::Vector2d> two_sides = {{-2.0, 0.8}, {2.0, -0.8}};
  auto hinge = [&](slip::Attitude s2, bool lateral) {
    TwoPlaneScene sc;
    sc.s2 = s2;
    sc.lateral = lateral;
    g.truth = MakeTwoPlaneScene(sc);
    g.sensors = StandAt(g.truth, lateral ? std::vector<Eigen::Vector2d>{{-1.5, 1.2}, {1.5, -1.2}} : two_sides);
  };
  if (name == "tab4-a" || name == "tab4-b" || name == "tab4-c") {
    const TwoPlaneScene sc = Tab4Scene(static_cast<char>(name.back() - 'a' + 'A'));
    g.truth = MakeTwoPlaneScene(sc);
    if (sc.step_m != 0.0) {
      // The trench's riser along y = 0 between S1 and the lowered S2 (on the right, y < 0).
      const auto& s1 = g.truth.surfaces()[0];
      const auto& s2 = g.truth.surfaces()[1];
      const double L = sc.half_length_m;
      auto z1 = [&](double x) { return s1.HeightAt(x, 0.0); };
      auto z2 = [&](double x) { return s2.HeightAt(x, 0.0); };
      g.truth = WithSurfaces(g.truth, {Riser({{-L, 0.0, z1(-L)}, {L, 0.0, z1(L)}, {L, 0.0, z2(L)}, {-L, 0.0, z2(-L)}},
                                             Eigen::Vector3d(0.0, -1.0, 0.0), sc.mu_s1)});
    }
    g.sensors = StandAt(g.truth, sc.lateral ? std::vector<Eigen::Vector2d>{{-1.5, 1.2}, {1.5, -1.2}} : two_sides);
  } else if (name == "fig9-front") {
    hinge(slip::Attitude{0.0, Deg(15.0)}, false);
  } else if (name == "fig9-lateral") {
    hinge(slip::Attitude{Deg(15.0), 0.0}, true);
  } else if (name == "fig9-oblique") {
    hinge(slip::Attitude{Deg(10.0), Deg(11.3)}, false);
  } else if (name == "ramp") {
    g.truth = ProfileScene({{3.0, 0.0, 0.0}, {2.0, Deg(15.0), 0.0}, {3.0, 0.0, 0.0}}, -3.0, 2.0, 0.6);
    g.sensors = StandAt(g.truth, {{-1.5, 0.8}, {3.5, -0.8}});
  } else if (name == "ridge") {
    g.truth = ProfileScene({{2.0, 0.0, 0.0}, {2.0, Deg(12.0), 0.0}, {2.0, Deg(-12.0), 0.0}, {2.0, 0.0, 0.0}}, -4.0,
                           2.0, 0.6);
    g.sensors = StandAt(g.truth, {{-3.0, 0.8}, {3.0, -0.8}});
  } else if (name == "valley") {
    g.truth = ProfileScene({{2.0, 0.0, 0.0}, {1.5, Deg(-10.0), 0.0}, {1.5, Deg(10.0), 0.0}, {2.0, 0.0, 0.0}}, -3.5,
                           2.0, 0.6);
    g.sensors = StandAt(g.truth, {{-2.5, 0.8}, {2.5, -0.8}});
  } else if (name == "step") {
    g.truth = ProfileScene({{3.0, 0.0, 0.0}, {3.0, 0.0, 0.12}}, -3.0, 2.0, 0.6);
    g.sensors = StandAt(g.truth, {{-1.8, 0.8}, {1.8, -0.8}});
  } else if (name == "two-ramp") {
    const TwoRampScene sc;
    const TerrainMap m = MakeTwoRampScene(sc);
    const double Lg = sc.height_m / std::tan(sc.gentle_rad), Ls = sc.height_m / std::tan(sc.steep_rad);
    // The wall between the gentle ramp (y > 0, higher) and the ground and steep ramp (y < 0).
    g.truth = WithSurfaces(m, {Riser({{0.0, 0.0, 0.0}, {Lg - Ls, 0.0, 0.0}, {Lg, 0.0, sc.height_m}},
                                     Eigen::Vector3d(0.0, -1.0, 0.0), sc.mu_s)});
    g.sensors = StandAt(g.truth, {{-1.5, -1.5}, {-1.5, 1.5}, {Lg + 1.5, 0.0}});
  } else {
    std::string known;
    for (const auto& [n, what] : GeneratedSceneCatalogue()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown scene '" + name + "' (known: " + known + ")");
  }
  return g;
}

LidarModel RealLidarModel(const std::string& name) {
  LidarModel m;
  m.range_noise_m = 0.02;
  m.outlier_fraction = 0.0;
  m.min_range_m = 0.5;
  if (name == "vlp16") {
    m.beams = 16;
    m.min_elevation_rad = slip::DegToRad(-15.0);
    m.max_elevation_rad = slip::DegToRad(15.0);
    m.azimuth_step_rad = slip::DegToRad(0.2);
    m.max_range_m = 100.0;
  } else if (name == "hdl32") {
    m.beams = 32;
    m.min_elevation_rad = slip::DegToRad(-30.67);
    m.max_elevation_rad = slip::DegToRad(10.67);
    m.azimuth_step_rad = slip::DegToRad(0.16);
    m.max_range_m = 100.0;
  } else if (name == "os1-64" || name == "os1-128") {
    m.beams = name == "os1-64" ? 64 : 128;
    m.min_elevation_rad = slip::DegToRad(-22.5);
    m.max_elevation_rad = slip::DegToRad(22.5);
    m.azimuth_step_rad = slip::DegToRad(0.35);
    m.max_range_m = 120.0;
  } else {
    throw std::invalid_argument("unknown LiDAR model '" + name + "' (known: vlp16, hdl32, os1-64, os1-128)");
  }
  return m;
}

}  // namespace slipnav::maps
