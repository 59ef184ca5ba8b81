// ROS messages ↔ slipnav plain data.

#include "conversions.h"

#include <algorithm>
#include <cmath>

#include <tf2/LinearMath/Quaternion.h>

#include "slipnav/traversability/colours.h"
#include "slipnav/traversability/costmap_files.h"

namespace slipnav::ros_node {
namespace {

std_msgs::ColorRGBA Colour(double r, double g, double b, double a = 1.0) {
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(r);
  c.g = static_cast<float>(g);
  c.b = static_cast<float>(b);
  c.a = static_cast<float>(a);
  return c;
}

std_msgs::ColorRGBA Colour(const traversability::Rgb& c) { return Colour(c.r, c.g, c.b); }

geometry_msgs::Point Point(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Ear clipping of a simple polygon seen from above (either orientation): triangles as index triples.
std::vector<std::array<std::size_t, 3>> Triangulate(const std::vector<Eigen::Vector3d>& poly) {
  std::vector<std::size_t> idx(poly.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  double area2 = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  if (area2 < 0.0) std::reverse(idx.begin(), idx.end());  // counter-clockwise from here on
  std::vector<std::array<std::size_t, 3>> tris;
  std::size_t guard = 0;
  while (idx.size() > 3 && guard++ < 4 * poly.size() * poly.size()) {
    bool clipped = false;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const std::size_t i0 = idx[(k + idx.size() - 1) % idx.size()], i1 = idx[k], i2 = idx[(k + 1) % idx.size()];
      const Eigen::Vector2d a = poly[i0].head<2>(), b = poly[i1].head<2>(), c = poly[i2].head<2>();
      if (Cross(a, b, c) <= 0.0) continue;  // reflex
      bool empty = true;
      for (std::size_t j : idx) {
        if (j == i0 || j == i1 || j == i2) continue;
        const Eigen::Vector2d p = poly[j].head<2>();
        if (Cross(a, b, p) >= 0.0 && Cross(b, c, p) >= 0.0 && Cross(c, a, p) >= 0.0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      tris.push_back({i0, i1, i2});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
      break;
    }
    if (!clipped) break;  // degenerate (self-touching) polygon: what is left is not drawn
  }
  if (idx.size() == 3) tris.push_back({idx[0], idx[1], idx[2]});
  return tris;
}

visualization_msgs::Marker BaseMarker(const std::string& ns, int id, int type, const std::string& frame,
                                      const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color = Colour(1, 1, 1);
  return m;
}

}  // namespace

perception::Cloud CloudFromMessage(const sensor_msgs::PointCloud2& msg, const Eigen::Isometry3d& T_fixed_cloud,
                                   const perception::ReadOptions& options) {
  perception::PointCloud2View view;
  view.height = msg.height;
  view.width = msg.width;
  view.point_step = msg.point_step;
  view.row_step = msg.row_step;
  view.is_bigendian = msg.is_bigendian != 0;
  for (const auto& f : msg.fields) view.fields.push_back({f.name, f.offset, f.datatype, f.count});
  view.data = msg.data.data();
  view.data_size = msg.data.size();
  const std::string source = "PointCloud2 in frame '" + msg.header.frame_id + "' (seq " + std::to_string(msg.header.seq) + ")";
  return perception::DecodePointCloud2(view, T_fixed_cloud, options, source);
}

std::int8_t OccupancyValue(float isg, double threshold) {
  if (!std::isfinite(isg)) return -1;
  // map_server (mode scale, negate 0): p = (255 − pixel)/255; p < free_thresh → 0, else
  // 99·(p − free)/(occupied − free); lethal (100) exactly where Isg < threshold.
  const int pixel = traversability::CostmapPixel(isg);
  const double p = (255.0 - pixel) / 255.0, occupied = 1.0 - threshold, free = 0.1;
  if (isg < threshold) return 100;
  if (p < free) return 0;
  return static_cast<std::int8_t>(std::min(99L, std::lround(99.0 * (p - free) / (occupied - free))));
}

nav_msgs::OccupancyGrid GridFromCostmap(const traversability::Costmap& cm, int heading, double threshold,
                                        const std::string& frame, const ros::Time& stamp) {
  nav_msgs::OccupancyGrid g;
  g.header.frame_id = frame;
  g.header.stamp = stamp;
  g.info.map_load_time = stamp;
  g.info.resolution = static_cast<float>(cm.resolution_m);
  g.info.width = static_cast<std::uint32_t>(cm.width);
  g.info.height = static_cast<std::uint32_t>(cm.height);
  g.info.origin.position.x = cm.origin_xy.x();
  g.info.origin.position.y = cm.origin_xy.y();
  g.info.origin.orientation.w = 1.0;
  g.data.resize(static_cast<std::size_t>(cm.width) * cm.height);
  for (int r = 0; r < cm.height; ++r)  // row 0 at the lowest y, as in both
    for (int c = 0; c < cm.width; ++c)
      g.data[static_cast<std::size_t>(r) * cm.width + c] =
          OccupancyValue(heading < 0 ? cm.WorstAt(r, c) : cm.At(heading, r, c), threshold);
  return g;
}

visualization_msgs::MarkerArray TerrainMarkers(const maps::TerrainMap& map, const std::string& frame,
                                               const ros::Time& stamp) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker tri = BaseMarker("surfaces", 0, visualization_msgs::Marker::TRIANGLE_LIST, frame, stamp);
  for (const maps::PlanarSurface& s : map.surfaces()) {
    if (s.n_W.z() < 0.2) continue;  // a wall: no area seen from above
    const std_msgs::ColorRGBA colour = Colour(traversability::SlopeColour(s.InclinationRad(), s.traversable));
    for (const auto& t : Triangulate(s.boundary_W))
      for (std::size_t i : t) {
        tri.points.push_back(Point(s.boundary_W[i]));
        tri.colors.push_back(colour);
      }
  }
  out.markers.push_back(tri);
  visualization_msgs::Marker lines = BaseMarker("edges", 0, visualization_msgs::Marker::LINE_LIST, frame, stamp);
  lines.scale.x = 0.03;
  for (const maps::Edge& e : map.edges()) {
    const std_msgs::ColorRGBA c = e.shape == maps::EdgeShape::kConvex    ? Colour(0.8, 0.1, 0.1)
                                  : e.shape == maps::EdgeShape::kConcave ? Colour(0.1, 0.25, 0.8)
                                                                         : Colour(0.05, 0.05, 0.05);
    lines.points.push_back(Point(e.a_W));
    lines.points.push_back(Point(e.b_W));
    lines.colors.push_back(c);
    lines.colors.push_back(c);
  }
  out.markers.push_back(lines);
  return out;
}

visualization_msgs::Marker ObstacleMarker(const maps::OccupancyMap& occupancy, const std::string& frame,
                                          const ros::Time& stamp) {
  visualization_msgs::Marker m = BaseMarker("obstacles", 0, visualization_msgs::Marker::CUBE_LIST, frame, stamp);
  m.scale.x = m.scale.y = m.scale.z = occupancy.resolution_m;
  m.color = Colour(0.35, 0.35, 0.38, 0.9);
  for (const Eigen::Vector3d& p : occupancy.occupied_W) m.points.push_back(Point(p));
  if (m.points.empty()) m.action = visualization_msgs::Marker::DELETE;
  return m;
}

nav_msgs::Path PathFromPlan(const planner::PlanReport& plan, const maps::TerrainMap& map, const std::string& frame,
                            const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.frame_id = frame;
  path.header.stamp = stamp;
  for (const planner::PathState& s : plan.path) {
    geometry_msgs::PoseStamped p;
    p.header = path.header;
    p.pose.position.x = s.pose.x;
    p.pose.position.y = s.pose.y;
    p.pose.position.z = map.HeightAt(s.pose.x, s.pose.y).value_or(0.0) + 0.05;
    tf2::Quaternion q;
    q.setRPY(0.0, 0.0, s.pose.yaw_rad);
    p.pose.orientation.x = q.x();
    p.pose.orientation.y = q.y();
    p.pose.orientation.z = q.z();
    p.pose.orientation.w = q.w();
    path.poses.push_back(p);
  }
  return path;
}

visualization_msgs::MarkerArray IsgMarkers(const planner::PlanReport& plan, const maps::TerrainMap& map,
                                           const std::string& frame, const ros::Time& stamp) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker m = BaseMarker("plan_isg", 0, visualization_msgs::Marker::SPHERE_LIST, frame, stamp);
  m.scale.x = m.scale.y = m.scale.z = 0.08;
  for (const planner::PathState& s : plan.path) {
    geometry_msgs::Point p;
    p.x = s.pose.x;
    p.y = s.pose.y;
    p.z = map.HeightAt(s.pose.x, s.pose.y).value_or(0.0) + 0.05;
    m.points.push_back(p);
    m.colors.push_back(Colour(traversability::IsgColour(s.verdict.isg)));
  }
  if (m.points.empty()) m.action = visualization_msgs::Marker::DELETE;
  out.markers.push_back(m);
  return out;
}

}  // namespace slipnav::ros_node
