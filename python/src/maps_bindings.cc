// maps: the terrain map (surfaces, edges, pairs as Python objects with numpy arrays), its file,
// tiles of it, the occupancy map's file, and the generated scenes with their LiDAR simulator.

#include <optional>

#include "bindings.h"
#include "slipnav/maps/io/occupancy.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/maps/sim/scenes.h"
#include "slipnav/maps/terrain_map.h"

namespace slipnav::python {
namespace {

using maps::TerrainMap;

std::string ShapeName(maps::EdgeShape s) {
  switch (s) {
    case maps::EdgeShape::kConvex: return "convex";
    case maps::EdgeShape::kConcave: return "concave";
    case maps::EdgeShape::kStep: return "step";
  }
  return "?";
}

maps::EdgeShape ShapeOf(const std::string& name) {
  if (name == "convex") return maps::EdgeShape::kConvex;
  if (name == "concave") return maps::EdgeShape::kConcave;
  if (name == "step") return maps::EdgeShape::kStep;
  throw py::value_error("shape: unknown value '" + name + "' (known: convex, concave, step)");
}

Eigen::AlignedBox2d BoxOf(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) { return {lo, hi}; }

void BindSurface(py::module_& m) {
  py::class_<maps::PlanarSurface>(m, "Surface", "A planar surface n·p + d = 0 with its boundary polygon (W frame, m)")
      .def(py::init<>())
      .def_property(
          "normal", [](const maps::PlanarSurface& s) { return s.n_W; },
          [](maps::PlanarSurface& s, const Eigen::Vector3d& n) { s.n_W = n; }, "unit normal in W (n_z ≥ 0)")
      .def_readwrite("offset_m", &maps::PlanarSurface::offset_m)
      .def_property(
          "boundary", [](const maps::PlanarSurface& s) { return PointsToArray(s.boundary_W); },
          [](maps::PlanarSurface& s, const py::object& b) { s.boundary_W = ArrayToPoints<double>(b, "boundary"); },
          "(N, 3) polygon on the plane, counter-clockwise seen from above")
      .def_readwrite("area_m2", &maps::PlanarSurface::area_m2)
      .def_readwrite("inlier_count", &maps::PlanarSurface::inlier_count)
      .def_readwrite("fit_rms_m", &maps::PlanarSurface::fit_rms_m)
      .def_readwrite("normal_covariance", &maps::PlanarSurface::normal_covariance)
      .def_readwrite("mu_s", &maps::PlanarSurface::mu_s)
      .def_readwrite("traversable", &maps::PlanarSurface::traversable)
      .def_property_readonly("inclination_rad", &maps::PlanarSurface::InclinationRad)
      .def("height_at", &maps::PlanarSurface::HeightAt, py::arg("x"), py::arg("y"));
  py::class_<maps::Edge>(m, "Edge", "An edge between two adjacent surfaces")
      .def(py::init<>())
      .def_readwrite("a", &maps::Edge::a_W)
      .def_readwrite("b", &maps::Edge::b_W)
      .def_readwrite("surface1", &maps::Edge::surface1)
      .def_readwrite("surface2", &maps::Edge::surface2)
      .def_readwrite("dihedral_rad", &maps::Edge::dihedral_rad)
      .def_property(
          "shape", [](const maps::Edge& e) { return ShapeName(e.shape); },
          [](maps::Edge& e, const std::string& s) { e.shape = ShapeOf(s); }, "convex, concave or step")
      .def_readwrite("step_height_m", &maps::Edge::step_height_m);
  py::class_<maps::SurfacePair>(m, "SurfacePair", "Two surfaces a robot can straddle, and the edge between them")
      .def(py::init<>())
      .def_readwrite("surface1", &maps::SurfacePair::surface1)
      .def_readwrite("surface2", &maps::SurfacePair::surface2)
      .def_readwrite("edge", &maps::SurfacePair::edge);
}

py::array_t<std::int32_t> SurfacesAt(const TerrainMap& map, const py::object& xy) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(xy);
  if (!a || a.ndim() != 2 || a.shape(1) != 2) throw py::value_error("xy: expected an (N, 2) array");
  const Eigen::Map<const Eigen::Matrix2Xd> pts(a.data(), 2, a.shape(0));
  std::vector<maps::SurfaceId> ids;
  {
    py::gil_scoped_release release;
    map.SurfacesAt(pts, &ids);
  }
  return py::array_t<std::int32_t>(static_cast<py::ssize_t>(ids.size()), ids.data());
}

void BindTerrainMap(py::module_& m) {
  py::class_<TerrainMap, std::shared_ptr<TerrainMap>>(m, "TerrainMap",
                                                      "Planar surfaces, edges and pairs, with a 2.5D index")
      .def(py::init([](std::vector<maps::PlanarSurface> s, std::vector<maps::Edge> e, std::vector<maps::SurfacePair> p,
                       double index_resolution_m, const Eigen::Vector3d& frame_origin_m) {
             maps::IndexOptions io;
             io.resolution_m = index_resolution_m;
             return std::make_shared<TerrainMap>(std::move(s), std::move(e), std::move(p), io, frame_origin_m);
           }),
           py::arg("surfaces"), py::arg("edges") = std::vector<maps::Edge>{},
           py::arg("pairs") = std::vector<maps::SurfacePair>{}, py::arg("index_resolution_m") = 0.05,
           py::arg("frame_origin_m") = Eigen::Vector3d::Zero())
      .def_property_readonly("frame_origin_m", &TerrainMap::frame_origin_m,
                             "the shift subtracted from the recording's coordinates (a georeferenced cloud's origin)")
      .def_property_readonly("surfaces", &TerrainMap::surfaces)
      .def_property_readonly("edges", &TerrainMap::edges)
      .def_property_readonly("pairs", &TerrainMap::pairs)
      .def_property_readonly("min_xy", &TerrainMap::min_xy)
      .def_property_readonly("max_xy", &TerrainMap::max_xy)
      .def_property_readonly("index_resolution_m", [](const TerrainMap& t) { return t.index_options().resolution_m; })
      .def("surface_at", &TerrainMap::SurfaceAt, py::arg("x"), py::arg("y"), "the surface id under (x, y), or -1")
      .def("height_at", &TerrainMap::HeightAt, py::arg("x"), py::arg("y"), "the ground's height, or None")
      .def("surfaces_at", &SurfacesAt, py::arg("xy"), "surface ids (-1: none) under each row of an (N, 2) array")
      .def(
          "crop",
          [](const TerrainMap& t, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
            return std::make_shared<TerrainMap>(maps::CropTerrainMap(t, BoxOf(lo, hi)));
          },
          py::arg("min_xy"), py::arg("max_xy"), py::call_guard<py::gil_scoped_release>(),
          "the tile of the map that answers as the map inside the box")
      .def(
          "crop_json",
          [](const TerrainMap& t, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
            return maps::io::TerrainMapToJson(maps::CropTerrainMapParts(t, BoxOf(lo, hi)));
          },
          py::arg("min_xy"), py::arg("max_xy"), py::call_guard<py::gil_scoped_release>(),
          "crop(min_xy, max_xy).to_json() without building the crop's index: a tile to send")
      .def("to_json", [](const TerrainMap& t) { return maps::io::TerrainMapToJson(t); },
           py::call_guard<py::gil_scoped_release>())
      .def_static(
          "from_json",
          [](const std::string& text) { return std::make_shared<TerrainMap>(maps::io::TerrainMapFromJson(text)); },
          py::arg("text"), py::call_guard<py::gil_scoped_release>())
      .def("save", [](const TerrainMap& t, const std::string& path) { maps::io::SaveTerrainMap(t, path); },
           py::arg("path"))
      .def(py::pickle([](const TerrainMap& t) { return maps::io::TerrainMapToJson(t); },
                      [](const std::string& text) {
                        py::gil_scoped_release release;
                        return std::make_shared<TerrainMap>(maps::io::TerrainMapFromJson(text, "<pickled map>"));
                      }))
      .def("__repr__", [](const TerrainMap& t) {
        return "<slipnav.TerrainMap: " + std::to_string(t.surfaces().size()) + " surfaces, " +
               std::to_string(t.edges().size()) + " edges>";
      });
  m.def("load_terrain_map", [](const std::string& p) { return std::make_shared<TerrainMap>(maps::io::LoadTerrainMap(p)); },
        py::arg("path"), "Reads a terrain map JSON (slipnav segment's output)");
}

void BindOccupancy(py::module_& m) {
  m.def(
      "read_occupancy_bt",
      [](const std::string& path) {
        const maps::OccupancyMap o = maps::io::ReadOccupancyBt(path);
        return py::make_tuple(PointsToArray(o.occupied_W), o.resolution_m);
      },
      py::arg("path"), "An OctoMap .bt: (occupied cell centres (N, 3), resolution_m)");
  m.def(
      "write_occupancy_bt",
      [](const std::string& path, const py::object& points, double resolution_m) {
        maps::io::WriteOccupancyBt(path, {resolution_m, ArrayToPoints<double>(points, "points")});
      },
      py::arg("path"), py::arg("points"), py::arg("resolution_m"));
}

void BindScenes(py::module_& m) {
  py::module_ s = m.def_submodule("scenes", "Analytic and generated scenes with their ground truth");
  s.def("two_ramp", [] { return std::make_shared<TerrainMap>(maps::MakeTwoRampScene()); },
        "The planner's default scene: a steep and a gentle ramp to a plateau");
  s.def(
      "ramp",
      [](double slope_rad, double length_m, double mu_s) {
        return std::make_shared<TerrainMap>(maps::MakeRampScene(slope_rad, length_m, mu_s));
      },
      py::arg("slope_rad"), py::arg("length_m"), py::arg("mu_s") = 0.6);
  s.def(
      "terrain_field", [](double length_m) { return std::make_shared<TerrainMap>(maps::MakeTerrainField(length_m).truth); },
      py::arg("length_m"),
      "The benchmark field's terrain: level ground, ramps, ridges, valleys and steps along +x, 12 m wide");
  s.def("catalogue", &maps::GeneratedSceneCatalogue, "(name, description) of every generated scene");
  s.def(
      "generated",
      [](const std::string& name) {
        maps::GeneratedScene g = maps::MakeGeneratedScene(name);
        py::list sensors;
        for (const auto& p : g.sensors) sensors.append(py::make_tuple(p.position_W, p.yaw_rad));
        py::dict d;
        d["name"] = g.name;
        d["truth"] = std::make_shared<TerrainMap>(std::move(g.truth));
        d["sensors"] = sensors;
        return d;
      },
      py::arg("name"), "A generated scene: {'name', 'truth' (TerrainMap), 'sensors' [(position, yaw_rad)]}");
  s.def(
      "sample_lidar",
      [](const std::string& name, std::uint64_t seed, const std::string& sensor, const py::object& poses) {
        const maps::GeneratedScene g = maps::MakeGeneratedScene(name);
        const maps::LidarModel model = sensor.empty() ? g.lidar : maps::RealLidarModel(sensor);
        std::vector<maps::SensorPose> at = g.sensors;
        if (!poses.is_none()) {
          at.clear();
          for (const auto& p : poses.cast<std::vector<std::pair<Eigen::Vector3d, double>>>()) at.push_back({p.first, p.second});
        }
        maps::SampledCloud c;
        {
          py::gil_scoped_release release;
          c = maps::SampleLidar(g.truth, at, model, seed);
        }
        return py::make_tuple(PointsToArray(c.points_W),
                              py::array_t<std::int32_t>(static_cast<py::ssize_t>(c.truth_surface.size()),
                                                        c.truth_surface.data()));
      },
      py::arg("name"), py::arg("seed") = 1, py::arg("sensor") = "", py::arg("poses") = py::none(),
      "The scene's simulated LiDAR returns: (points (N, 3), truth surface per point). `sensor`: a real "
      "spinning LiDAR (vlp16, hdl32, os1-64, os1-128) instead of the scene's own; `poses`: [(position, "
      "yaw_rad)] instead of the scene's own");
}

}  // namespace

void BindMaps(py::module_& m) {
  BindSurface(m);
  BindTerrainMap(m);
  BindOccupancy(m);
  BindScenes(m);
}

}  // namespace slipnav::python
