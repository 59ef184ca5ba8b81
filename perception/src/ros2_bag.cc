// A ROS 2 bag → one cloud: sensor_msgs/msg/PointCloud2 on one topic, in a window of recording time,
// each cloud brought into the fixed frame by the bag's /tf and /tf_static, accumulated as ROS 1
// bags are.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "bag_tf.h"
#include "cdr.h"
#include "point_fields.h"
#include "readers.h"
#include "ros2_bag.h"

namespace slipnav::perception::internal {
namespace {

constexpr const char* kPointCloud2 = "sensor_msgs/msg/PointCloud2";
constexpr const char* kTfMessage = "tf2_msgs/msg/TFMessage";
constexpr std::uint64_t kForever = std::numeric_limits<std::uint64_t>::max();

std::string ListTopics(const Ros2Survey& survey) {
  std::vector<TopicSummary> topics;
  for (const auto& [topic, t] : survey.topics) topics.push_back({topic, t.type, t.messages});
  return DescribeBagTopics(topics, kPointCloud2);
}

// `first_ns` + `s` seconds, saturating (a window past the recording's end is an empty window).
std::uint64_t After(std::uint64_t first_ns, double s) {
  if (!std::isfinite(s)) return kForever;
  const double ns = std::round(s * 1e9);
  if (ns >= static_cast<double>(kForever - first_ns)) return kForever;
  return first_ns + static_cast<std::uint64_t>(ns);
}

// /tf and /tf_static of every file into `tf` (static ones kept for all time, as tf2 does).
void ReadTransforms(const std::vector<std::unique_ptr<Ros2Storage>>& files, const std::vector<std::string>& paths,
                    const Ros2Survey& survey, BagTransforms* tf) {
  std::set<std::string> topics;
  for (const char* name : {"/tf", "/tf_static"}) {
    const auto t = survey.topics.find(name);
    if (t != survey.topics.end() && t->second.type == kTfMessage && t->second.encoding == "cdr" && t->second.messages > 0)
      topics.insert(name);
  }
  if (topics.empty()) return;
  tf->Begin(static_cast<double>(survey.last_ns - std::min(survey.first_ns, survey.last_ns)) * 1e-9);
  std::vector<StampedTransform> transforms;
  for (std::size_t i = 0; i < files.size(); ++i)
    files[i]->Messages(topics, 0, kForever, [&](const std::string& topic, std::uint64_t, const std::uint8_t* data,
                                                std::uint64_t size) {
      transforms.clear();
      if (!ParseCdrTfMessage(data, size, &transforms))
        throw InputError(paths[i] + ": a message on '" + topic + "' is not a well-formed TFMessage in CDR");
      for (const StampedTransform& t : transforms) tf->Add(t, topic == "/tf_static");
    });
}

}  // namespace

Cloud ReadRos2Bag(const std::vector<std::string>& paths, const std::string& storage, const ReadOptions& opt,
                  ReadReport* report) {
  const std::string& name = paths.front();
  std::vector<std::unique_ptr<Ros2Storage>> files;
  Ros2Survey survey;
  report->used_index = true;
  for (const std::string& path : paths) {
    files.push_back(storage == "sqlite3" ? OpenSqlite(path) : OpenMcap(path));
    files.back()->Survey(&survey);
    report->used_index = report->used_index && files.back()->indexed();
  }
  report->format = storage;
  if (opt.topic.empty()) throw InputError(name + ": a bag needs a topic (--topic NAME); " + ListTopics(survey));
  const auto topic = survey.topics.find(opt.topic);
  if (topic == survey.topics.end() || topic->second.messages == 0)
    throw InputError(name + ": no messages on topic '" + opt.topic + "'; " + ListTopics(survey));
  if (topic->second.type != kPointCloud2 || topic->second.encoding != "cdr")
    throw InputError(name + ": topic '" + opt.topic + "' carries " + topic->second.type + " (" +
                     topic->second.encoding + "), not sensor_msgs/msg/PointCloud2 in CDR; " + ListTopics(survey));

  BagTransforms tf;
  if (opt.use_tf) ReadTransforms(files, paths, survey, &tf);
  const std::uint64_t begin_ns = After(survey.first_ns, opt.start_s), end_ns = After(survey.first_ns, opt.end_s);
  Cloud out;
  for (std::size_t i = 0; i < files.size(); ++i) {
    files[i]->Messages({opt.topic}, begin_ns, end_ns, [&](const std::string&, std::uint64_t, const std::uint8_t* data,
                                                           std::uint64_t size) {
      ++report->messages_in_topic;
      if (opt.max_messages > 0 && report->messages >= opt.max_messages) return;
      const std::string source = paths[i] + " (message " + std::to_string(report->messages) + ")";
      PointCloud2View view;
      CdrHeader header;
      if (!ParseCdrPointCloud2(data, size, &view, &header))
        throw InputError(source + ": not a well-formed CDR PointCloud2 (a length runs past the message)");
      CheckPointBudget(static_cast<std::int64_t>(out.points.size()) +
                           static_cast<std::int64_t>(static_cast<std::uint64_t>(view.width) * view.height),
                       opt.max_points, paths[i]);
      ++report->messages;
      Eigen::Isometry3d T = opt.T_fixed;
      if (!tf.empty()) {
        if (report->fixed_frame.empty())
          report->fixed_frame = opt.fixed_frame.empty() ? tf.RootOf(header.frame_id) : opt.fixed_frame;
        Eigen::Isometry3d T_fixed_cloud;
        if (header.sec < 0 || !tf.Lookup(report->fixed_frame, header.frame_id, static_cast<std::uint32_t>(header.sec),
                                         header.nanosec, &T_fixed_cloud)) {
          ++report->skipped_no_transform;
          return;
        }
        T = opt.T_fixed * T_fixed_cloud;
      }
      if (out.points.empty()) report->organized = view.height > 1;
      report->fields.clear();
      AppendPointCloud2(view, T, opt, source, &out, report);
      out.sensor_m = T.translation() - report->origin_m;  // the last cloud's sensor, shifted as its points
    });
    report->warnings.insert(report->warnings.end(), files[i]->warnings.begin(), files[i]->warnings.end());
  }
  if (report->messages_in_topic == 0)
    ThrowEmptyWindow(name, opt, static_cast<double>(survey.last_ns - survey.first_ns) * 1e-9);
  RequireSomeBagPoints(out, *report, opt, name);
  return out;
}

}  // namespace slipnav::perception::internal
