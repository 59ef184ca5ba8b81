// ROS 1 bags through Debian's rosbag_storage (no ROS installation needed): sensor_msgs/PointCloud2
// messages on one topic, accumulated under one fixed transform.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <string_view>
#include <vector>

#include <bzlib.h>
#include <roslz4/lz4s.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>

#include "bag_tf.h"
#include "byte_reader.h"
#include "point_fields.h"
#include "slipnav/common/errors.h"
#include "readers.h"

namespace slipnav::perception {
namespace internal {
namespace {

// rosbag_storage trusts every length and offset a bag declares: a corrupt record length makes it
// allocate up to 4 GB, a connection header whose field lengths run past its record is parsed out of
// bounds, an index offset is followed into any part of a chunk, and ROS message deserialisation
// resizes a vector to a declared length before it checks the buffer (found by fuzz/targets). So the
// bag is checked here first, exactly as far as rosbag will read it (format 2.0, rosbag's
// Bag::startReadingVersion200 and message reads):
//  - the file is a sequence of records [u32 header length, header fields, u32 data length, data],
//    each inside the file, each header a list of [u32 length, "name=value"] inside its header;
//  - the bag header's index position is a record, followed by its connection count of connection
//    records (whose data is a header too) and its chunk count of chunk-info records, each pointing
//    at a chunk followed by as many index records as the chunk info counts;
//  - every chunk decompresses (none, bz2, lz4) to its declared size (≤ 1 GiB) and holds records
//    again, and every index entry points at a message record of its chunk.
// PointCloud2 messages are then decoded by a bounded reader (below) instead of ROS deserialisation.
constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;  // 1 GiB uncompressed; rosbag writes ~768 KB
constexpr std::uint64_t kMaxRecordHeaderBytes = 1ull << 20;

using Reader = ByteReader;

using Fields = std::map<std::string, std::string, std::less<>>;

// Parses a header (a list of [u32 length, "name=value"]); false if a field runs past it.
bool ParseFields(const std::uint8_t* p, std::uint64_t size, Fields* out) {
  Reader h{p, size};
  while (h.left > 0) {
    std::uint32_t len = 0;
    if (!h.U32(&len) || len > h.left) return false;
    const std::string_view field(reinterpret_cast<const char*>(h.p), len);
    h.Skip(len);
    const auto eq = field.find('=');
    if (eq == std::string_view::npos) return false;
    if (out) (*out)[std::string(field.substr(0, eq))] = std::string(field.substr(eq + 1));
  }
  return true;
}

template <class T>
bool FieldValue(const Fields& f, std::string_view name, T* v) {
  const auto it = f.find(name);
  if (it == f.end() || it->second.size() != sizeof(T)) return false;
  std::memcpy(v, it->second.data(), sizeof(T));
  return true;
}

struct Record {
  std::uint64_t at{0};  // offset of its header length
  char op{0};
  Fields fields;
  std::uint64_t data_at{0}, data_len{0};
};

class BagChecker {
 public:
  explicit BagChecker(const std::string& path) : path_(path), f_(path, std::ios::binary) {}

  void Check() {
    if (!f_) Fail("cannot open", false);
    f_.seekg(0, std::ios::end);
    const auto size = static_cast<std::uint64_t>(f_.tellg());
    constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
    char magic[kMagic.size()] = {};
    f_.seekg(0);
    f_.read(magic, static_cast<std::streamsize>(kMagic.size()));
    if (!f_ || std::string_view(magic, kMagic.size()) != kMagic)
      throw InputError(path_ + ": not a ROS 1 bag (format 2.0 starts with '#ROSBAG V2.0')");
    std::vector<Record> top = FileRecords(kMagic.size(), size);
    std::map<std::uint64_t, std::size_t> index_of;
    for (std::size_t i = 0; i < top.size(); ++i) index_of[top[i].at] = i;
    if (top.empty() || top[0].op != 0x03) Fail("no bag header record first");
    std::uint64_t index_pos = 0;
    std::uint32_t conn_count = 0, chunk_count = 0;
    if (!FieldValue(top[0].fields, "index_pos", &index_pos) || !FieldValue(top[0].fields, "conn_count", &conn_count) ||
        !FieldValue(top[0].fields, "chunk_count", &chunk_count))
      Fail("a bag header without index_pos, conn_count and chunk_count");
    if (conn_count == 0 && chunk_count == 0) return;
    const auto it = index_of.find(index_pos);
    if (it == index_of.end()) Fail("the index position is not a record (an unindexed bag: run `rosbag reindex`)");
    std::size_t r = it->second;
    for (std::uint32_t k = 0; k < conn_count; ++k, ++r) {
      if (r >= top.size() || top[r].op != 0x07) Fail("fewer connection records than the bag header counts");
      if (!DataIsHeader(top[r])) Fail("a connection record whose header data runs past it");
    }
    for (std::uint32_t k = 0; k < chunk_count; ++k, ++r) {
      if (r >= top.size() || top[r].op != 0x06) Fail("fewer chunk-info records than the bag header counts");
      std::uint64_t chunk_pos = 0;
      std::uint32_t count = 0;
      if (!FieldValue(top[r].fields, "chunk_pos", &chunk_pos) || !FieldValue(top[r].fields, "count", &count) ||
          std::uint64_t{count} * 8 > top[r].data_len)
        Fail("a malformed chunk-info record");
      const auto c = index_of.find(chunk_pos);
      if (c == index_of.end() || top[c->second].op != 0x05) Fail("a chunk info that points at no chunk");
      CheckChunk(top, c->second, count);
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& what, bool corrupt = true) const {
    throw InputError(path_ + (corrupt ? ": corrupt ROS bag: " : ": ") + what);
  }

  // Records of [begin, end) of the file, headers read (a bag can be far larger than memory).
  std::vector<Record> FileRecords(std::uint64_t begin, std::uint64_t end) {
    std::vector<Record> out;
    std::vector<std::uint8_t> header;
    std::uint64_t pos = begin;
    auto u32_at = [&](std::uint64_t at, std::uint32_t* v) {
      if (end - at < 4) return false;
      f_.seekg(static_cast<std::streamoff>(at));
      f_.read(reinterpret_cast<char*>(v), 4);
      return static_cast<bool>(f_);
    };
    while (pos < end) {
      Record rec;
      rec.at = pos;
      std::uint32_t header_len = 0, data_len = 0;
      if (!u32_at(pos, &header_len) || header_len > end - pos - 4 || header_len > kMaxRecordHeaderBytes)
        Fail("a record header runs past the end");
      header.resize(header_len);
      f_.read(reinterpret_cast<char*>(header.data()), header_len);
      if (!f_ || !ParseFields(header.data(), header_len, &rec.fields)) Fail("a header field runs past its header");
      const auto op = rec.fields.find("op");
      if (op == rec.fields.end() || op->second.size() != 1) Fail("a record without its op code");
      rec.op = op->second[0];
      rec.data_at = pos + 4 + header_len + 4;
      if (!u32_at(pos + 4 + header_len, &data_len) || data_len > end - rec.data_at)
        Fail("a record's data runs past the end");
      rec.data_len = data_len;
      pos = rec.data_at + data_len;
      out.push_back(std::move(rec));
    }
    return out;
  }

  std::vector<std::uint8_t> Data(const Record& r) {
    std::vector<std::uint8_t> d(r.data_len);
    f_.seekg(static_cast<std::streamoff>(r.data_at));
    f_.read(reinterpret_cast<char*>(d.data()), static_cast<std::streamsize>(d.size()));
    if (!f_) Fail("a record's data cannot be read");
    return d;
  }

  bool DataIsHeader(const Record& r) {
    const std::vector<std::uint8_t> d = Data(r);
    return ParseFields(d.data(), d.size(), nullptr);
  }

  // A chunk: its content decompresses to its size and is records again; the `count` records after
  // it are index records whose entries point at message records of the chunk.
  void CheckChunk(const std::vector<Record>& top, std::size_t chunk, std::uint32_t count) {
    const Record& c = top[chunk];
    std::uint32_t size = 0;
    const auto comp = c.fields.find("compression");
    if (!FieldValue(c.fields, "size", &size) || comp == c.fields.end()) Fail("a chunk without size or compression");
    if (size > kMaxChunkBytes) Fail("a chunk above 1 GiB");
    std::vector<std::uint8_t> raw = Data(c), content;
    if (comp->second == "none") {
      if (raw.size() != size) Fail("an uncompressed chunk whose size disagrees with its data");
      content = std::move(raw);
    } else if (comp->second == "bz2") {
      content.resize(size);
      unsigned int out_len = size;
      if (BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(content.data()), &out_len, reinterpret_cast<char*>(raw.data()),
                                     static_cast<unsigned int>(raw.size()), 0, 0) != BZ_OK || out_len != size)
        Fail("a bz2 chunk that does not decompress to its size");
    } else if (comp->second == "lz4") {
      content.resize(size);
      unsigned int out_len = size;
      if (roslz4_buffToBuffDecompress(reinterpret_cast<char*>(raw.data()), static_cast<unsigned int>(raw.size()),
                                      reinterpret_cast<char*>(content.data()), &out_len) != ROSLZ4_OK ||
          out_len != size)
        Fail("an lz4 chunk that does not decompress to its size");
    } else {
      Fail("a chunk with unknown compression '" + comp->second + "'");
    }
    // The chunk's records; the offsets of its message records.
    std::set<std::uint64_t> messages;
    Reader r{content.data(), content.size()};
    while (r.left > 0) {
      const std::uint64_t at = content.size() - r.left;
      std::uint32_t header_len = 0, data_len = 0;
      Fields fields;
      if (!r.U32(&header_len) || header_len > r.left || !ParseFields(r.p, header_len, &fields))
        Fail("a record header inside a chunk runs past it");
      r.Skip(header_len);
      if (!r.U32(&data_len) || data_len > r.left) Fail("a record's data inside a chunk runs past it");
      const auto op = fields.find("op");
      if (op == fields.end() || op->second.size() != 1) Fail("a record without its op code inside a chunk");
      if (op->second[0] == 0x02) messages.insert(at);
      if (op->second[0] == 0x07 && !ParseFields(r.p, data_len, nullptr)) Fail("a connection header runs past it");
      r.Skip(data_len);
    }
    for (std::uint32_t k = 0; k < count; ++k) {
      const std::size_t i = chunk + 1 + k;
      std::uint32_t entries = 0;
      if (i >= top.size() || top[i].op != 0x04 || !FieldValue(top[i].fields, "count", &entries) ||
          std::uint64_t{entries} * 12 > top[i].data_len)
        Fail("a chunk without the index records its chunk info counts");
      const std::vector<std::uint8_t> d = Data(top[i]);
      for (std::uint32_t e = 0; e < entries; ++e) {
        std::uint32_t offset = 0;
        std::memcpy(&offset, d.data() + 12 * e + 8, 4);  // (sec, nsec, offset)
        if (!messages.count(offset)) Fail("an index entry that points at no message of its chunk");
      }
    }
  }

  std::string path_;
  std::ifstream f_;
};

void CheckBagStructure(const std::string& path) { BagChecker(path).Check(); }

// sensor_msgs/PointCloud2 in its ROS 1 serialisation, every length checked against the message.
struct RawPointCloud2 {
  std::uint32_t stamp_sec{0}, stamp_nsec{0};
  std::string frame_id;
  std::uint32_t height{0}, width{0}, point_step{0};
  bool big_endian{false};
  std::vector<PackedField> fields;
  const std::uint8_t* data{nullptr};
  std::uint64_t data_size{0};
};

bool ParsePointCloud2(const std::uint8_t* p, std::uint64_t size, RawPointCloud2* m) {
  Reader r{p, size};
  std::uint32_t v = 0;
  auto string = [&](std::string* s) {
    std::uint32_t len = 0;
    if (!r.U32(&len) || len > r.left) return false;
    if (s) s->assign(reinterpret_cast<const char*>(r.p), len);
    return r.Skip(len);
  };
  auto byte = [&](std::uint8_t* b) {
    if (r.left < 1) return false;
    *b = *r.p;
    return r.Skip(1);
  };
  if (!r.U32(&v) || !r.U32(&m->stamp_sec) || !r.U32(&m->stamp_nsec) || !string(&m->frame_id)) return false;
  if (!r.U32(&m->height) || !r.U32(&m->width)) return false;
  std::uint32_t n_fields = 0;
  if (!r.U32(&n_fields) || n_fields > r.left / 13) return false;  // a field takes ≥ 13 bytes
  for (std::uint32_t k = 0; k < n_fields; ++k) {
    PackedField f;
    std::uint8_t datatype = 0;
    if (!string(&f.name) || !r.U32(&f.offset) || !byte(&datatype) || !r.U32(&f.count)) return false;
    f.datatype = datatype;
    m->fields.push_back(f);
  }
  std::uint8_t big = 0;
  std::uint32_t row_step = 0, data_len = 0;
  if (!byte(&big) || !r.U32(&m->point_step) || !r.U32(&row_step) || !r.U32(&data_len) || data_len > r.left)
    return false;
  m->big_endian = big != 0;
  m->data = r.p;
  m->data_size = data_len;
  return true;
}

// "the bag's PointCloud2 topics: /points (263 messages), ..." or, without one, every topic and type.
std::string PointCloud2Topics(rosbag::Bag& bag) {
  constexpr const char* kCloud = "sensor_msgs/PointCloud2";
  rosbag::View all(bag);
  std::map<std::string, std::string> type_of;
  for (const rosbag::ConnectionInfo* c : all.getConnections()) type_of[c->topic] = c->datatype;
  std::vector<TopicSummary> topics;
  for (const auto& [topic, type] : type_of)  // counted only where they are listed with a count
    topics.push_back({topic, type,
                      type == kCloud ? static_cast<std::int64_t>(rosbag::View(bag, rosbag::TopicQuery(topic)).size()) : 0});
  return DescribeBagTopics(topics, kCloud);
}

}  // namespace

Cloud ReadBag(const std::string& path, const ReadOptions& opt, ReadReport* report) {
  report->format = "bag";
  CheckBagStructure(path);
  // One rosbag::Bag per thread, opened and closed for each file: constructing one loads its
  // encryption plugins through pluginlib (6.8 ms; reopening costs 0.2 ms).
  static thread_local rosbag::Bag bag;
  struct Closer {
    rosbag::Bag& b;
    ~Closer() {
      try {
        b.close();
      } catch (...) {  // closing a bag opened for reading writes nothing; never throws out of here
      }
    }
  } closer{bag};
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw InputError(path + ": not a readable ROS 1 bag (" + e.what() + ")");
  }
  Cloud out;
  try {
    if (opt.topic.empty()) throw InputError(path + ": a bag needs a topic (--topic NAME); " + PointCloud2Topics(bag));
    BagTransforms tf;
    if (opt.use_tf) tf.Read(bag, path);
    if (rosbag::View(bag, rosbag::TopicQuery(opt.topic)).size() == 0)
      throw InputError(path + ": no messages on topic '" + opt.topic + "'; " + PointCloud2Topics(bag));
    // The window, in seconds from the bag's first message (ros::Time holds 2^32 s: clamped there).
    rosbag::View whole(bag);
    const ros::Time first = whole.getBeginTime();
    auto after = [&](double s) {
      const double t = std::min(first.toSec() + s, 4.0e9);
      return std::isfinite(t) ? ros::Time(t) : ros::TIME_MAX;
    };
    rosbag::View view(bag, rosbag::TopicQuery(opt.topic), after(opt.start_s), after(opt.end_s));
    report->messages_in_topic = static_cast<std::int64_t>(view.size());
    if (view.size() == 0) ThrowEmptyWindow(path, opt, (whole.getEndTime() - first).toSec());
    for (const rosbag::MessageInstance& m : view) {
      if (opt.max_messages > 0 && report->messages >= opt.max_messages) break;
      if (m.getDataType() != ros::message_traits::DataType<sensor_msgs::PointCloud2>::value() ||
          m.getMD5Sum() != ros::message_traits::MD5Sum<sensor_msgs::PointCloud2>::value())
        throw InputError(path + ": topic '" + opt.topic + "' carries " + m.getDataType() +
                         ", not sensor_msgs/PointCloud2; " + PointCloud2Topics(bag));
      std::vector<std::uint8_t> raw(m.size());
      ros::serialization::OStream stream(raw.data(), static_cast<std::uint32_t>(raw.size()));
      m.write(stream);
      RawPointCloud2 msg;
      if (!ParsePointCloud2(raw.data(), raw.size(), &msg))
        throw InputError(path + ": message " + std::to_string(report->messages) + " on '" + opt.topic +
                         "' is not a well-formed PointCloud2 (a length runs past the message)");
      internal::PackedCloud pc;
      pc.data = msg.data;
      pc.data_size = msg.data_size;
      pc.n_points = static_cast<std::size_t>(msg.width) * msg.height;
      pc.point_step = msg.point_step;
      pc.big_endian = msg.big_endian;
      pc.fields = std::move(msg.fields);
      CheckPointBudget(static_cast<std::int64_t>(out.points.size()) + static_cast<std::int64_t>(pc.n_points),
                       opt.max_points, path);
      Eigen::Isometry3d T = opt.T_fixed;
      if (!tf.empty()) {
        if (report->fixed_frame.empty())
          report->fixed_frame = opt.fixed_frame.empty() ? tf.RootOf(msg.frame_id) : opt.fixed_frame;
        Eigen::Isometry3d T_fixed_cloud;
        if (!tf.Lookup(report->fixed_frame, msg.frame_id, msg.stamp_sec, msg.stamp_nsec, &T_fixed_cloud)) {
          ++report->skipped_no_transform;
          ++report->messages;
          continue;
        }
        T = opt.T_fixed * T_fixed_cloud;
      }
      if (out.points.empty()) report->organized = msg.height > 1;
      report->fields.clear();
      AppendPacked(pc, T, opt, path + " (message " + std::to_string(report->messages) + ")", &out, report);
      out.sensor_m = T.translation() - report->origin_m;  // the last cloud's sensor, shifted as its points
      ++report->messages;
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": bag data unreadable (" + e.what() + ")");
  }
  RequireSomeBagPoints(out, *report, opt, path);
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
    throw DataError(path + ": cannot write the bag (" + std::string(e.what()) + ")");
  }
}

}  // namespace slipnav::perception
