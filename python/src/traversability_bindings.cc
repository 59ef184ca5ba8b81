// traversability: the robot standing on the map (a verdict per pose, or arrays of them) and
// costmaps as numpy arrays, whole or by windows of a grid, with their map_server files.

#include <limits>
#include <memory>
#include <optional>

#include "bindings.h"
#include "slipnav/traversability/body_collision.h"
#include "slipnav/traversability/costmap.h"
#include "slipnav/traversability/costmap_files.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::python {
namespace {

namespace tr = traversability;
constexpr int kRejections = static_cast<int>(tr::Rejection::kCount);

std::shared_ptr<tr::PoseEvaluator> MakeEvaluator(std::shared_ptr<const maps::TerrainMap> map, const slip::RobotModel& robot,
                                                 double threshold, const std::string& model,
                                                 const std::string& delta_model, bool contact_set,
                                                 const py::object& occupancy, double occupancy_resolution_m,
                                                 double edge_snap_m, bool slope_only, const py::object& arm_support,
                                                 const py::object& map_bounds, double max_roughness_m,
                                                 double bridge_gap_m, double tip_threshold, double contact_deflection_m,
                                                 double height_uncertainty_m) {
  if (!map) throw py::value_error("map: None");
  tr::PoseEvaluatorOptions o;
  o.isg_threshold = threshold;
  if (!model.empty()) {
    const auto m = tr::ModelFromString(model);
    if (!m) throw py::value_error("model '" + model + "': use paper, mechanics or contact-set");
    o.model = *m;
  } else {  // the older switches
    o.model = contact_set ? tr::Model::kContactSet
              : DeltaModelOf(delta_model) == slip::DeltaModel::kMechanics ? tr::Model::kMechanics
                                                                          : tr::Model::kPaper;
  }
  o.edge_snap_m = edge_snap_m;
  o.slope_only = slope_only;
  o.max_roughness_m = max_roughness_m;
  o.bridge_gap_m = bridge_gap_m;
  o.tip_threshold = tip_threshold;
  o.contact_deflection_m = contact_deflection_m;
  o.height_uncertainty_m = height_uncertainty_m;
  if (!occupancy.is_none()) {
    const maps::OccupancyMap occ{occupancy_resolution_m, ArrayToPoints<double>(occupancy, "occupancy")};
    o.collision = std::make_shared<const tr::BodyCollision>(occ, tr::BodyBoxFor(robot));
  }
  if (!arm_support.is_none()) {
    const auto [theta1, d2] = arm_support.cast<std::pair<double, std::optional<double>>>();
    o.arm_support = slip::ArmState{theta1, d2};
  }
  if (!map_bounds.is_none()) {
    const auto [lo, hi] = map_bounds.cast<std::pair<Eigen::Vector2d, Eigen::Vector2d>>();
    o.map_bounds_xy = Eigen::AlignedBox2d(lo, hi);
  }
  return std::make_shared<tr::PoseEvaluator>(std::move(map), robot, o);
}

py::dict EvaluateMany(const tr::PoseEvaluator& ev, const py::handle& x, const py::handle& y, const py::handle& yaw) {
  const size_t n = CommonLength({{"x", x}, {"y", y}, {"yaw", yaw}});
  const std::vector<double> xs = BroadcastDoubles(x, n, "x"), ys = BroadcastDoubles(y, n, "y"),
                            yaws = BroadcastDoubles(yaw, n, "yaw");
  py::array_t<double> isg(static_cast<py::ssize_t>(n)), roll(static_cast<py::ssize_t>(n)),
      pitch(static_cast<py::ssize_t>(n)), rough(static_cast<py::ssize_t>(n)), tip(static_cast<py::ssize_t>(n));
  py::array_t<std::uint8_t> rejection(static_cast<py::ssize_t>(n)), contact_case(static_cast<py::ssize_t>(n)),
      bound(static_cast<py::ssize_t>(n));
  double *pi = isg.mutable_data(), *pr = roll.mutable_data(), *pp = pitch.mutable_data(), *ph = rough.mutable_data(),
         *pt = tip.mutable_data();
  std::uint8_t *pj = rejection.mutable_data(), *pc = contact_case.mutable_data(), *pb = bound.mutable_data();
  {
    py::gil_scoped_release release;
    for (size_t i = 0; i < n; ++i) {
      const tr::PoseVerdict v = ev.Evaluate(xs[i], ys[i], yaws[i]);
      pi[i] = v.isg;
      pj[i] = static_cast<std::uint8_t>(v.rejection);
      pc[i] = static_cast<std::uint8_t>(v.contact_case);
      pr[i] = v.robot.roll_rad;
      pp[i] = v.robot.pitch_rad;
      ph[i] = v.roughness_m;
      pt[i] = v.tip && v.tip->result.ok() ? v.tip->margin : std::numeric_limits<double>::quiet_NaN();
      pb[i] = static_cast<std::uint8_t>(v.bound);
    }
  }
  py::dict d;
  d["isg"] = isg;
  d["rejection"] = rejection;
  d["contact_case"] = contact_case;
  d["roll_rad"] = roll;
  d["pitch_rad"] = pitch;
  d["roughness_m"] = rough;
  d["tip_margin"] = tip;
  d["bound"] = bound;
  return d;
}

py::dict VerdictCounts(const tr::Costmap& c) {
  py::dict d;
  for (int r = 0; r < kRejections; ++r) d[py::str(std::string(tr::ToString(static_cast<tr::Rejection>(r))))] = c.verdicts[r];
  return d;
}

// A costmap from arrays: isg (headings, height, width) and worst (height, width), float32.
tr::Costmap CostmapFromArrays(const Eigen::Vector2d& origin_xy, double resolution_m, const py::object& isg,
                              const py::object& worst, const py::dict& verdicts, const Eigen::Vector3d& frame_origin_m) {
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(isg);
  const auto w = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(worst);
  if (!a || a.ndim() != 3) throw py::value_error("isg: expected a (headings, height, width) array");
  if (!w || w.ndim() != 2 || w.shape(0) != a.shape(1) || w.shape(1) != a.shape(2))
    throw py::value_error("worst: expected a (height, width) array matching isg");
  tr::Costmap c;
  c.origin_xy = origin_xy;
  c.frame_origin_m = frame_origin_m;
  c.resolution_m = resolution_m;
  c.headings = static_cast<int>(a.shape(0));
  c.height = static_cast<int>(a.shape(1));
  c.width = static_cast<int>(a.shape(2));
  c.isg.assign(a.data(), a.data() + a.size());
  c.worst.assign(w.data(), w.data() + w.size());
  for (int r = 0; r < kRejections; ++r) {
    const std::string name(tr::ToString(static_cast<tr::Rejection>(r)));
    if (verdicts.contains(name)) c.verdicts[r] = verdicts[name.c_str()].cast<std::int64_t>();
  }
  return c;
}

void BindVerdict(py::module_& m) {
  std::vector<std::string> names;
  for (int r = 0; r < kRejections; ++r) names.emplace_back(tr::ToString(static_cast<tr::Rejection>(r)));
  m.attr("REJECTIONS") = names;
  py::class_<tr::PoseVerdict>(m, "Verdict", "What happens to the robot standing at a pose")
      .def_property_readonly("valid", &tr::PoseVerdict::valid)
      .def_property_readonly("rejection", [](const tr::PoseVerdict& v) { return std::string(tr::ToString(v.rejection)); })
      .def_readonly("isg", &tr::PoseVerdict::isg)
      .def_readonly("roughness_m", &tr::PoseVerdict::roughness_m)
      .def_property_readonly("contact_case",
                             [](const tr::PoseVerdict& v) { return std::string(slip::ToString(v.contact_case)); })
      .def_readonly("single_surface", &tr::PoseVerdict::single_surface)
      .def_readonly("wheel_surface", &tr::PoseVerdict::wheel_surface)
      .def_readonly("wheel_touching", &tr::PoseVerdict::wheel_touching)
      .def_property_readonly("roll_rad", [](const tr::PoseVerdict& v) { return v.robot.roll_rad; })
      .def_property_readonly("pitch_rad", [](const tr::PoseVerdict& v) { return v.robot.pitch_rad; })
      .def_property_readonly("slip_status", [](const tr::PoseVerdict& v) { return std::string(slip::ToString(v.slip.status)); })
      .def_property_readonly("tip_margin", [](const tr::PoseVerdict& v) -> py::object {
        if (v.tip && v.tip->result.ok()) return py::cast(v.tip->margin);
        return py::none();
      })
      .def_property_readonly("tip_angle_rad", [](const tr::PoseVerdict& v) -> py::object {
        if (v.tip && v.tip->result.ok()) return py::cast(v.tip->result.angle_rad);
        return py::none();
      })
      .def_property_readonly("bound", [](const tr::PoseVerdict& v) { return std::string(tr::ToString(v.bound)); })
      .def_property_readonly("contact_set_margin", [](const tr::PoseVerdict& v) -> py::object {
        if (v.contact_set && v.contact_set->margin) return py::cast(*v.contact_set->margin);
        return py::none();
      })
      .def("__repr__", [](const tr::PoseVerdict& v) {
        return "<slipnav.Verdict " + std::string(tr::ToString(v.rejection)) + " isg=" + std::to_string(v.isg) + ">";
      });
}

void BindCostmap(py::module_& m) {
  py::class_<tr::CostmapGrid>(m, "CostmapGrid", "A costmap's grid: cell (r, c) centred at origin + ((c + ½)·res, (r + ½)·res)")
      .def(py::init([](const Eigen::Vector2d& o, double res, int width, int height) {
             return tr::CostmapGrid{o, res, width, height};
           }),
           py::arg("origin_xy"), py::arg("resolution_m"), py::arg("width"), py::arg("height"))
      .def_readonly("origin_xy", &tr::CostmapGrid::origin_xy)
      .def_readonly("resolution_m", &tr::CostmapGrid::resolution_m)
      .def_readonly("width", &tr::CostmapGrid::width)
      .def_readonly("height", &tr::CostmapGrid::height);
  m.def("costmap_grid", &tr::CostmapGridFor, py::arg("map"), py::arg("resolution_m"),
        "The grid `slipnav costmap` covers the map with");
  py::class_<tr::Costmap>(m, "Costmap", "Isg per heading and cell (NaN: no ground), and the worst case over headings")
      .def(py::init(&CostmapFromArrays), py::arg("origin_xy"), py::arg("resolution_m"), py::arg("isg"), py::arg("worst"),
           py::arg("verdicts") = py::dict(), py::arg("frame_origin_m") = Eigen::Vector3d::Zero())
      .def_readonly("frame_origin_m", &tr::Costmap::frame_origin_m)
      .def_readonly("origin_xy", &tr::Costmap::origin_xy)
      .def_readonly("resolution_m", &tr::Costmap::resolution_m)
      .def_readonly("width", &tr::Costmap::width)
      .def_readonly("height", &tr::Costmap::height)
      .def_readonly("headings", &tr::Costmap::headings)
      .def_property_readonly("isg",
                             [](const tr::Costmap& c) {
                               return py::array_t<float>({c.headings, c.height, c.width}, c.isg.data());
                             })
      .def_property_readonly("worst",
                             [](const tr::Costmap& c) { return py::array_t<float>({c.height, c.width}, c.worst.data()); })
      .def_property_readonly("verdicts", &VerdictCounts, "states (cell with ground × heading) by verdict")
      .def_property_readonly(
          "rejection",
          [](const tr::Costmap& c) -> py::object {
            if (c.rejection.empty()) return py::none();
            return py::array_t<std::uint8_t>({c.headings, c.height, c.width}, c.rejection.data());
          },
          "each state's verdict as an index into REJECTIONS, 255 for a cell without ground (None for a costmap "
          "made from arrays)")
      .def("yaw_rad", &tr::Costmap::YawRad, py::arg("heading"));
  m.def("write_costmap_files", &tr::WriteCostmapFiles, py::arg("costmap"), py::arg("threshold"), py::arg("dir"),
        "map_server maps (worst and per heading, PGM + YAML) and the raw layers, as `slipnav costmap` writes them");
}

}  // namespace

void BindTraversability(py::module_& m) {
  BindVerdict(m);
  BindCostmap(m);
  py::class_<tr::PoseEvaluator, std::shared_ptr<tr::PoseEvaluator>>(
      m, "Evaluator", "Evaluates poses (x, y, yaw) of the robot over a terrain map")
      .def(py::init(&MakeEvaluator), py::arg("map"), py::arg("robot") = slip::RobotModel{}, py::kw_only(),
           py::arg("threshold") = 0.2, py::arg("model") = "", py::arg("delta_model") = "rules",
           py::arg("contact_set") = false,
           py::arg("occupancy") = py::none(), py::arg("occupancy_resolution_m") = 0.05, py::arg("edge_snap_m") = 0.05,
           py::arg("slope_only") = false, py::arg("arm_support") = py::none(), py::arg("map_bounds") = py::none(),
           py::arg("max_roughness_m") = 0.05, py::arg("bridge_gap_m") = 0.1, py::arg("tip_threshold") = 0.2,
           py::arg("contact_deflection_m") = tr::PoseEvaluatorOptions{}.contact_deflection_m,
           py::arg("height_uncertainty_m") = tr::PoseEvaluatorOptions{}.height_uncertainty_m)
      .def("evaluate", &tr::PoseEvaluator::Evaluate, py::arg("x"), py::arg("y"), py::arg("yaw"),
           py::call_guard<py::gil_scoped_release>())
      .def("evaluate_many", &EvaluateMany, py::arg("x"), py::arg("y"), py::arg("yaw"),
           "Arrays of poses (numbers broadcast): dict of isg, rejection (index into REJECTIONS), contact_case "
           "(index into CONTACT_CASES), roll_rad, pitch_rad, roughness_m, tip_margin (NaN where no slip model ran) and "
           "bound (0: slip, 1: tip-over, the margin nearer its threshold)")
      .def_property_readonly("threshold", &tr::PoseEvaluator::isg_threshold)
      .def_property_readonly("bounds", [](const tr::PoseEvaluator& e) {
        return py::make_tuple(Eigen::Vector2d(e.bounds_xy().min()), Eigen::Vector2d(e.bounds_xy().max()));
      })
      .def_property_readonly("reach_xy_m", &tr::PoseEvaluator::reach_xy_m)
      .def(
          "costmap",
          [](const tr::PoseEvaluator& e, double res, int headings, int threads) {
            if (threads < 0) throw py::value_error("threads = " + std::to_string(threads) + ": must be >= 0 (0: one per core)");
            return tr::ComputeCostmap(e, {res, headings, threads});
          },
          py::arg("resolution_m") = 0.05, py::arg("headings") = 16, py::kw_only(), py::arg("threads") = 0,
          py::call_guard<py::gil_scoped_release>(),
          "The costmap of the whole map, on `threads` threads (0: one per core; the same costmap for any count)")
      .def(
          "costmap_window",
          [](const tr::PoseEvaluator& e, int headings, const tr::CostmapGrid& g, int row0, int col0, int rows, int cols) {
            return tr::ComputeCostmapWindow(e, headings, g, {row0, col0, rows, cols});
          },
          py::arg("headings"), py::arg("grid"), py::arg("row0"), py::arg("col0"), py::arg("rows"), py::arg("cols"),
          py::call_guard<py::gil_scoped_release>(),
          "Cells [row0, row0 + rows) × [col0, col0 + cols) of `grid`, each as on the whole grid")
      .def(
          "update_costmap",
          [](const tr::PoseEvaluator& e, tr::Costmap& cm, const Eigen::Vector2d& changed_min_xy,
             const Eigen::Vector2d& changed_max_xy, int threads) {
            if (threads < 0) throw py::value_error("threads = " + std::to_string(threads) + ": must be >= 0 (0: one per core)");
            const tr::CostmapGrid g{cm.origin_xy, cm.resolution_m, cm.width, cm.height};
            const tr::CellWindow w = tr::WindowAround(g, Eigen::AlignedBox2d(changed_min_xy, changed_max_xy), e.reach_xy_m());
            {
              py::gil_scoped_release release;
              tr::UpdateCostmapWindow(e, g, w, threads, &cm);
            }
            return py::make_tuple(w.row0, w.col0, w.rows, w.cols);
          },
          py::arg("costmap"), py::arg("changed_min_xy"), py::arg("changed_max_xy"), py::kw_only(), py::arg("threads") = 0,
          "Recomputes in place the cells of `costmap` (this evaluator's costmap() of an earlier map) that can see "
          "the box where the map changed, with this evaluator's map (the same bounds): the full costmap of the new "
          "map, bit for bit. Returns the window (row0, col0, rows, cols).");
}

}  // namespace slipnav::python
