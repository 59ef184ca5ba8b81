#pragma once
// A ROS 2 bag's storage files (MCAP, sqlite3) seen the same way: their topics, and the messages of
// chosen topics in a window of recording time. ReadRos2Bag() turns them into one cloud.

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "slipnav/perception/cloud.h"

namespace slipnav::perception::internal {

struct Ros2Topic {
  std::string type;        ///< "sensor_msgs/msg/PointCloud2"
  std::string encoding;    ///< "cdr"
  std::int64_t messages{0};
};

/// What a storage file holds, as its summary (or a scan) tells.
struct Ros2Survey {
  std::map<std::string, Ros2Topic> topics;
  std::uint64_t first_ns{std::numeric_limits<std::uint64_t>::max()};  ///< earliest recording time
  std::uint64_t last_ns{0};
};

/// A message's recording time [ns] and its serialised bytes (valid during the call only).
using Ros2MessageFn =
    std::function<void(const std::string& topic, std::uint64_t time_ns, const std::uint8_t* data, std::uint64_t size)>;

class Ros2Storage {
 public:
  virtual ~Ros2Storage() = default;
  /// Adds the file's topics, message counts and time range to `survey`.
  virtual void Survey(Ros2Survey* survey) = 0;
  /// Calls `fn` for each message on `topics` recorded in [begin_ns, end_ns], in the file's order.
  virtual void Messages(const std::set<std::string>& topics, std::uint64_t begin_ns, std::uint64_t end_ns,
                        const Ros2MessageFn& fn) = 0;
  /// Whether the file's own index located the messages (false: a scan of every record).
  virtual bool indexed() const = 0;
  std::vector<std::string> warnings;  ///< what was read but not as recorded
};

/// @throws InputError naming `path` when it is not a readable MCAP file / rosbag2 sqlite3 database.
std::unique_ptr<Ros2Storage> OpenMcap(const std::string& path);
std::unique_ptr<Ros2Storage> OpenSqlite(const std::string& path);

/// A ROS 2 bag: its files in order (a split bag), all of one storage ("mcap" or "sqlite3").
Cloud ReadRos2Bag(const std::vector<std::string>& paths, const std::string& storage, const ReadOptions& opt,
                  ReadReport* report);

}  // namespace slipnav::perception::internal
