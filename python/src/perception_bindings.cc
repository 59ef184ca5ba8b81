// perception: clouds as (N, 3) arrays in and out, and the pipeline from a cloud to the terrain map.

#include <cmath>
#include <limits>
#include <memory>

#include "bindings.h"
#include "slipnav/perception/cloud.h"
#include "slipnav/perception/pipeline.h"

namespace slipnav::python {
namespace {

/// What segment() returns: the terrain map (shared with the evaluators built on it) and the
/// per-point and occupancy arrays.
struct Segmented {
  std::shared_ptr<maps::TerrainMap> map;
  perception::SegmentResult rest;  // everything but the map
};

py::dict ReportToDict(const perception::ReadReport& r) {
  py::dict d;
  d["format"] = r.format;
  d["points_in_file"] = r.points_in_file;
  d["dropped_non_finite"] = r.dropped_non_finite;
  d["dropped_zero"] = r.dropped_zero;
  d["messages"] = r.messages;
  d["organized"] = r.organized;
  d["fields"] = r.fields;
  d["origin_m"] = Eigen::Vector3d(r.origin_m);
  d["messages_in_topic"] = r.messages_in_topic;
  d["fixed_frame"] = r.fixed_frame;
  d["skipped_no_transform"] = r.skipped_no_transform;
  d["used_index"] = r.used_index;
  d["warnings"] = r.warnings;
  return d;
}

// origin: "auto", "none" or three numbers [m].
void SetOrigin(const py::object& origin, perception::ReadOptions* o) {
  if (py::isinstance<py::str>(origin)) {
    const std::string mode = origin.cast<std::string>();
    if (mode == "auto") o->origin = perception::OriginMode::kAuto;
    else if (mode == "none") o->origin = perception::OriginMode::kNone;
    else throw py::value_error("origin '" + mode + "': expected 'auto', 'none' or (x, y, z) in metres");
    return;
  }
  const std::vector<double> xyz = origin.cast<std::vector<double>>();
  if (xyz.size() != 3 || !std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
    throw py::value_error("origin: expected 'auto', 'none' or (x, y, z) in metres");
  o->origin = perception::OriginMode::kGiven;
  o->origin_m = {xyz[0], xyz[1], xyz[2]};
}

py::object ReadCloud(const std::string& path, const std::string& topic, const std::string& format, int max_messages,
                     std::int64_t max_points, bool return_report, double metres_per_unit, const py::object& origin,
                     bool use_tf, const std::string& fixed_frame, double start_s, double end_s) {
  perception::ReadOptions o;
  o.topic = topic;
  o.format = format;
  o.max_messages = max_messages;
  o.max_points = max_points;
  if (!(metres_per_unit > 0.0) || !std::isfinite(metres_per_unit))
    throw py::value_error("metres_per_unit = " + std::to_string(metres_per_unit) + ": must be > 0");
  o.metres_per_unit = metres_per_unit;
  SetOrigin(origin, &o);
  o.use_tf = use_tf;
  o.fixed_frame = fixed_frame;
  o.start_s = start_s;
  o.end_s = end_s;
  perception::ReadReport report;
  perception::Cloud cloud;
  {
    py::gil_scoped_release release;
    cloud = perception::ReadCloud(path, o, &report);
  }
  py::array_t<float> points = PointsToArray(cloud.points);
  if (!return_report) return points;
  py::dict d = ReportToDict(report);
  d["mu_s"] = cloud.mu_s.empty() ? py::object(py::none())
                                 : py::object(py::array_t<float>(static_cast<py::ssize_t>(cloud.mu_s.size()), cloud.mu_s.data()));
  d["sensor_m"] = Eigen::Vector3d(cloud.sensor_m);
  d["ring"] = cloud.ring.empty() ? py::object(py::none())
                                 : py::object(py::array_t<std::uint16_t>(static_cast<py::ssize_t>(cloud.ring.size()),
                                                                         cloud.ring.data()));
  return py::make_tuple(points, d);
}

perception::PerceptionConfig ConfigOf(const std::string& config_path, const std::string& config_yaml,
                                      const std::string& up) {
  perception::PerceptionConfig c;
  if (!config_path.empty() && !config_yaml.empty())
    throw py::value_error("segment: give config_path or config_yaml, not both");
  if (!config_path.empty()) c = perception::LoadPerceptionConfig(config_path);
  if (!config_yaml.empty()) c = perception::PerceptionConfigFromYaml(config_yaml, "config_yaml");
  if (!up.empty()) {
    const double tilt = c.gravity.auto_max_tilt_rad;
    c.gravity = perception::ParseGravity(up);
    c.gravity.auto_max_tilt_rad = tilt;
  }
  return c;
}

Segmented Segment(const py::object& points, const std::string& up, const std::string& config_path,
                  const std::string& config_yaml, const py::object& mu_s, const py::object& sensor,
                  const py::object& threads, const py::object& start_voxel_m) {
  perception::Cloud cloud;
  cloud.points = ArrayToPoints<float>(points, "points");
  if (!sensor.is_none()) {
    const auto xyz = sensor.cast<std::vector<double>>();
    if (xyz.size() != 3 || !std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
      throw py::value_error("segment: sensor must be three finite numbers (x, y, z) [m]");
    cloud.sensor_m = {xyz[0], xyz[1], xyz[2]};
  }
  if (!mu_s.is_none()) {
    const std::vector<double> mu = BroadcastDoubles(mu_s, cloud.points.size(), "mu_s");
    cloud.mu_s.assign(mu.begin(), mu.end());
  }
  perception::PerceptionConfig config = ConfigOf(config_path, config_yaml, up);
  if (!threads.is_none()) {
    config.threads = threads.cast<int>();
    if (config.threads < 0) throw py::value_error("segment: threads must be >= 0 (0: one per core)");
  }
  if (!start_voxel_m.is_none()) {
    try {
      config = perception::CoarsenedTo(config, start_voxel_m.cast<double>());
    } catch (const std::invalid_argument& e) {
      throw py::value_error(std::string("segment: start_voxel_m: ") + e.what());
    }
  }
  Segmented s;
  {
    py::gil_scoped_release release;
    s.rest = perception::SegmentCloud(std::move(cloud), config);
  }
  s.map = std::make_shared<maps::TerrainMap>(std::move(s.rest.map));
  s.rest.map = {};
  return s;
}

}  // namespace

void BindPerception(py::module_& m) {
  m.def("read_cloud", &ReadCloud, py::arg("path"), py::kw_only(), py::arg("topic") = "", py::arg("format") = "",
        py::arg("max_messages") = 0, py::arg("max_points") = 60'000'000, py::arg("return_report") = false,
        py::arg("metres_per_unit") = 1.0, py::arg("origin") = "auto", py::arg("use_tf") = true,
        py::arg("fixed_frame") = "", py::arg("start_s") = 0.0,
        py::arg("end_s") = std::numeric_limits<double>::infinity(),
        "Reads a PCD, PLY, text file, ROS 1 bag or ROS 2 bag (.mcap, .db3 or its folder; with `topic`): the valid points as an (N, 3) float32 "
        "array, or (points, report) with return_report, the report holding the per-point mu_s where the "
        "file has one, the per-point beam (ring) where it has a ring field, the sensor_m and the origin_m subtracted. Coordinates are scaled by metres_per_unit (0.001 for "
        "millimetres) and shifted by `origin` ('auto': a round kilometre near the data when a coordinate is "
        "beyond 10 km; 'none'; or (x, y, z) [m]) in double, before they become float. A bag with /tf brings "
        "each cloud into `fixed_frame` (default: the TF tree's root) at its stamp, unless use_tf is False; "
        "start_s and end_s choose the messages recorded that many seconds after the bag's first one. "
        "Raises DataError naming the file and the problem.");
  m.def(
      "write_pcd",
      [](const std::string& path, const py::object& points, const std::string& encoding) {
        perception::Cloud c;
        c.points = ArrayToPoints<float>(points, "points");
        perception::WritePcd(path, c, encoding);
      },
      py::arg("path"), py::arg("points"), py::arg("encoding") = "binary_compressed");
  py::class_<Segmented>(m, "SegmentResult", "The terrain map of a cloud, with what perception found per point")
      .def_readonly("map", &Segmented::map)
      .def_property_readonly("point_surface",
                             [](const Segmented& s) {
                               const auto& v = s.rest.point_surface;
                               return py::array_t<std::int32_t>(static_cast<py::ssize_t>(v.size()), v.data());
                             })
      .def_property_readonly("points_world", [](const Segmented& s) { return PointsToArray(s.rest.points_world); })
      .def_property_readonly("occupancy", [](const Segmented& s) { return PointsToArray(s.rest.occupancy.occupied_W); })
      .def_property_readonly("occupancy_resolution_m", [](const Segmented& s) { return s.rest.occupancy.resolution_m; })
      .def_property_readonly("R_world_cloud", [](const Segmented& s) { return s.rest.R_world_cloud; })
      .def_property_readonly("up_in_cloud", [](const Segmented& s) { return s.rest.up_in_cloud; })
      .def_property_readonly("voxel_m", [](const Segmented& s) { return s.rest.voxel_m; })
      .def_property_readonly("times_s", [](const Segmented& s) {
        const auto& t = s.rest.times;
        py::dict d;
        for (const auto& [name, seconds] : {std::pair<const char*, double>{"level", t.level}, {"voxelize", t.voxelize},
                                            {"normals", t.normals}, {"grow", t.grow}, {"refine", t.refine},
                                            {"boundaries", t.boundaries}, {"edges", t.edges}, {"total", t.total}})
          d[name] = seconds;
        return d;
      });
  m.def("segment", &Segment, py::arg("points"), py::kw_only(), py::arg("up") = "", py::arg("config_path") = "",
        py::arg("config_yaml") = "", py::arg("mu_s") = py::none(), py::arg("sensor") = py::none(),
        py::arg("threads") = py::none(), py::arg("start_voxel_m") = py::none(),
        "The perception pipeline on an (N, 3) cloud: up as `slipnav segment --up` takes it (none, auto, "
        "x,y,z, rpy:..., quat:...; empty: the config's), the configuration from a YAML file or text. "
        "`sensor`: where a single scan's sensor stood, in the points' frame (default: their origin; "
        "read_cloud's report gives it as sensor_m). `threads`: of the per-voxel stages (0: one per core; "
        "default: the config's), the same map for any count. `start_voxel_m`: start at this voxel, as the "
        "pipeline runs once its voxel has grown to it (a previous scan's voxel_m): the same map for every "
        "scan that coarsens that far, without the passes at the finer voxels (a stream of one sensor's scans).");
}

}  // namespace slipnav::python
