// ROS 1 bags through Debian's rosbag_storage (no ROS installation needed): sensor_msgs/PointCloud2
// messages on one topic, accumulated under one fixed transform.

#include <set>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>

#include "point_fields.h"
#include "readers.h"

namespace slipnav::perception {
namespace internal {

Cloud ReadBag(const std::string& path, const ReadOptions& opt, ReadReport* report) {
  if (opt.topic.empty()) throw InputError(path + ": a bag needs a topic (--topic NAME)");
  report->format = "bag";
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw InputError(path + ": not a readable ROS 1 bag (" + e.what() + ")");
  }
  Cloud out;
  try {
    rosbag::View view(bag, rosbag::TopicQuery(opt.topic));
    if (view.size() == 0) {
      rosbag::View all(bag);
      std::set<std::string> topics;
      for (const rosbag::ConnectionInfo* c : all.getConnections()) topics.insert(c->topic + " [" + c->datatype + "]");
      std::string list;
      for (const auto& t : topics) list += (list.empty() ? "" : ", ") + t;
      throw InputError(path + ": no messages on topic '" + opt.topic + "' (the bag has: " +
                       (list.empty() ? "no topics" : list) + ")");
    }
    for (const rosbag::MessageInstance& m : view) {
      if (opt.max_messages > 0 && report->messages >= opt.max_messages) break;
      sensor_msgs::PointCloud2::ConstPtr msg = m.instantiate<sensor_msgs::PointCloud2>();
      if (!msg)
        throw InputError(path + ": topic '" + opt.topic + "' carries " + m.getDataType() +
                         ", not sensor_msgs/PointCloud2");
      internal::PackedCloud pc;
      pc.data = msg->data.data();
      pc.data_size = msg->data.size();
      pc.n_points = static_cast<std::size_t>(msg->width) * msg->height;
      pc.point_step = msg->point_step;
      pc.big_endian = msg->is_bigendian;
      for (const auto& f : msg->fields) pc.fields.push_back({f.name, f.offset, f.datatype, f.count});
      CheckPointBudget(static_cast<std::int64_t>(out.points.size()) + static_cast<std::int64_t>(pc.n_points),
                       opt.max_points, path);
      if (report->messages == 0) report->organized = msg->height > 1;
      report->fields.clear();
      AppendPacked(pc, opt.T_fixed, opt.max_abs_coordinate_m,
                   path + " (message " + std::to_string(report->messages) + ")", &out, report);
      ++report->messages;
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": bag data unreadable (" + e.what() + ")");
  }
  RequireSomePoints(out, *report, path);
  return out;
}

}  // namespace internal

void WritePointCloud2Bag(const std::string& path, const std::string& topic, const std::vector<Cloud>& clouds,
                         const std::string& frame_id) {
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    std::uint32_t seq = 0;
    for (const Cloud& c : clouds) {
      sensor_msgs::PointCloud2 msg;
      msg.header.seq = seq;
      msg.header.stamp = ros::Time(1 + seq, 0);
      msg.header.frame_id = frame_id;
      msg.height = 1;
      msg.width = static_cast<std::uint32_t>(c.points.size());
      const char* names[3] = {"x", "y", "z"};
      for (std::uint32_t k = 0; k < 3; ++k) {
        sensor_msgs::PointField f;
        f.name = names[k];
        f.offset = 4 * k;
        f.datatype = sensor_msgs::PointField::FLOAT32;
        f.count = 1;
        msg.fields.push_back(f);
      }
      msg.is_bigendian = false;
      msg.point_step = 12;
      msg.row_step = msg.point_step * msg.width;
      msg.is_dense = true;
      msg.data.resize(static_cast<std::size_t>(msg.row_step));
      for (std::size_t i = 0; i < c.points.size(); ++i) std::memcpy(&msg.data[12 * i], c.points[i].data(), 12);
      bag.write(topic, msg.header.stamp, msg);
      ++seq;
    }
    bag.close();
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write the bag (" + std::string(e.what()) + ")");
  }
}

}  // namespace slipnav::perception
