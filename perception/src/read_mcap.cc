// ROS 2 bags in MCAP (ROS 2's default storage since Iron): sensor_msgs/msg/PointCloud2 in CDR on one
// topic, accumulated as ROS 1 bags are. Our own reader of the MCAP records (mcap.dev/spec) and of
// CDR, every length checked against what is left before it is used; chunks uncompressed, lz4
// (frame format) or zstd. The file is scanned linearly (the summary is not needed for that), so a
// bag cut off mid-recording is read up to its last whole message, with a warning.

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "byte_reader.h"
#include "point_fields.h"
#include "readers.h"

namespace slipnav::perception::internal {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;  // 1 GiB uncompressed; recorders write a few MB
constexpr const char* kPointCloud2 = "sensor_msgs/msg/PointCloud2";

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kDataEnd = 0x0F,
};

using Fields = ByteReader;  // MCAP is little-endian

struct Channel {
  std::string topic, message_encoding;
  std::uint16_t schema_id{0};
};

// Per topic over every file of a bag: its message type and count.
struct TopicCount {
  std::string type;
  std::int64_t messages{0};
};
using TopicCounts = std::map<std::string, TopicCount>;

std::string ListTopics(const TopicCounts& counts) {
  std::vector<TopicSummary> topics;
  for (const auto& [topic, t] : counts) topics.push_back({topic, t.type, t.messages});
  return DescribeBagTopics(topics, kPointCloud2);
}
// CDR (XCDR1, as ROS 2's rmw writes it): a 4-byte encapsulation header (0x00 0x01 little-endian,
// 0x00 0x00 big-endian), then the fields, each aligned to its size from the end of that header.
class Cdr {
 public:
  Cdr(const std::uint8_t* data, std::uint64_t size) : base_(data + 4), size_(size >= 4 ? size - 4 : 0) {
    ok_ = size >= 4 && data[0] == 0x00 && (data[1] == 0x00 || data[1] == 0x01);
    big_endian_ = ok_ && data[1] == 0x00;
  }
  bool ok() const { return ok_; }
  bool big_endian() const { return big_endian_; }
  bool U8(std::uint8_t* v) {
    if (!ok_ || pos_ >= size_) return ok_ = false;
    *v = base_[pos_++];
    return true;
  }
  bool U32(std::uint32_t* v) {
    pos_ = (pos_ + 3) & ~std::uint64_t{3};
    if (!ok_ || pos_ > size_ || size_ - pos_ < 4) return ok_ = false;
    std::memcpy(v, base_ + pos_, 4);
    if (big_endian_) *v = __builtin_bswap32(*v);
    pos_ += 4;
    return true;
  }
  // A string: its length with the terminating NUL, then the bytes.
  bool String(std::string* s) {
    std::uint32_t n = 0;
    if (!U32(&n) || n > size_ - pos_) return ok_ = false;
    s->assign(reinterpret_cast<const char*>(base_ + pos_), n > 0 ? n - 1 : 0);
    pos_ += n;
    return true;
  }
  // A sequence<uint8>: its length, then the bytes (not copied).
  bool Bytes(const std::uint8_t** data, std::uint32_t* n) {
    if (!U32(n) || *n > size_ - pos_) return ok_ = false;
    *data = base_ + pos_;
    pos_ += *n;
    return true;
  }
  std::uint64_t left() const { return size_ - pos_; }

 private:
  const std::uint8_t* base_;
  std::uint64_t size_, pos_{0};
  bool ok_{false}, big_endian_{false};
};

// sensor_msgs/msg/PointCloud2 in CDR → the plain view (its data pointing into `msg`).
bool ParseCdrPointCloud2(const std::uint8_t* msg, std::uint64_t size, PointCloud2View* out, std::string* frame_id) {
  Cdr c(msg, size);
  std::uint32_t sec = 0, nanosec = 0, n_fields = 0;
  if (!c.U32(&sec) || !c.U32(&nanosec) || !c.String(frame_id) || !c.U32(&out->height) || !c.U32(&out->width) ||
      !c.U32(&n_fields) || n_fields > c.left() / 13)  // a field takes ≥ 13 bytes
    return false;
  for (std::uint32_t k = 0; k < n_fields; ++k) {
    PointCloud2View::Field f;
    std::uint8_t datatype = 0;
    if (!c.String(&f.name) || !c.U32(&f.offset) || !c.U8(&datatype) || !c.U32(&f.count)) return false;
    f.datatype = datatype;
    out->fields.push_back(std::move(f));
  }
  std::uint8_t big = 0;
  std::uint32_t n_data = 0;
  if (!c.U8(&big) || !c.U32(&out->point_step) || !c.U32(&out->row_step) || !c.Bytes(&out->data, &n_data)) return false;
  out->is_bigendian = big != 0;
  out->data_size = n_data;
  return true;  // is_dense and any padding after it are not needed
}

// Grows `out` while a decompressor fills it, never past `size`: a chunk's declared size bounds the
// allocation but is not allocated up front (a corrupt chunk may declare a gigabyte for a few bytes).
// `step(dst, capacity, &written)` returns 1 when the stream is complete, 0 for more, -1 on an error
// or an input that ends before the stream does (so that every call makes progress or stops).
template <class Step>
bool Inflate(std::uint64_t size, std::vector<std::uint8_t>* out, Step step) {
  std::uint64_t have = 0;
  out->clear();
  for (;;) {
    if (have == out->size()) {
      if (out->size() >= size) {
        // Full at the declared size: the stream must end here, with nothing more to give.
        std::uint8_t probe = 0;
        std::size_t extra = 0;
        const int r = step(&probe, 1, &extra);
        return r == 1 && extra == 0;
      }
      out->resize(std::min<std::uint64_t>(size, std::max<std::uint64_t>(64 * 1024, 2 * out->size())));
    }
    std::size_t written = 0;
    const int r = step(out->data() + have, out->size() - have, &written);
    if (r < 0) return false;
    have += written;
    if (r == 1) {
      out->resize(have);
      return have == size;
    }
  }
}

// Decompresses a chunk's records into `out` (exactly `size` bytes, as the chunk declares).
bool Decompress(const std::string& compression, const std::uint8_t* in, std::uint64_t n, std::uint64_t size,
                std::vector<std::uint8_t>* out, std::string* why) {
  if (compression.empty()) {
    if (n != size) return *why = "an uncompressed chunk's size disagrees with its records", false;
    out->assign(in, in + n);
    return true;
  }
  if (compression == "zstd") {
    std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> ctx(ZSTD_createDCtx(), ZSTD_freeDCtx);
    ZSTD_inBuffer src{in, static_cast<std::size_t>(n), 0};
    const bool ok = ctx && Inflate(size, out, [&](std::uint8_t* dst, std::size_t cap, std::size_t* written) {
      ZSTD_outBuffer o{dst, cap, 0};
      const std::size_t r = ZSTD_decompressStream(ctx.get(), &o, &src);
      *written = o.pos;
      if (ZSTD_isError(r)) return -1;
      if (r == 0) return 1;
      return src.pos == src.size && o.pos < o.size ? -1 : 0;  // input ended mid-frame
    });
    if (!ok) return *why = "a zstd chunk does not decompress to its declared size", false;
    return true;
  }
  if (compression == "lz4") {
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) return *why = "lz4 context", false;
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(raw, LZ4F_freeDecompressionContext);
    std::size_t done_in = 0;
    const bool ok = Inflate(size, out, [&](std::uint8_t* dst, std::size_t cap, std::size_t* written) {
      std::size_t src = static_cast<std::size_t>(n) - done_in, dst_size = cap;
      const std::size_t hint = LZ4F_decompress(ctx.get(), dst, &dst_size, in + done_in, &src, nullptr);
      done_in += src;
      *written = dst_size;
      if (LZ4F_isError(hint)) return -1;
      if (hint == 0) return 1;
      return done_in == n && dst_size == 0 ? -1 : 0;  // input ended mid-frame
    });
    if (!ok) return *why = "an lz4 chunk does not decompress to its declared size", false;
    return true;
  }
  return *why = "a chunk compressed with '" + compression + "' (known: none, lz4, zstd)", false;
}

class McapReader {
 public:
  McapReader(const std::string& path, const ReadOptions& opt, ReadReport* report, Cloud* out, TopicCounts* topics)
      : path_(path), opt_(opt), report_(report), out_(out), topics_(topics) {}

  void Read(const std::vector<std::uint8_t>& file) {
    if (file.size() < 8 || std::memcmp(file.data(), kMagic, 8) != 0)
      throw InputError(path_ + ": not an MCAP file (no MCAP magic)");
    Records(file.data() + 8, file.size() - 8, /*top_level=*/true);
  }

  bool truncated() const { return truncated_; }

 private:
  // The records of the file (top level: a cut-off file ends the scan with a warning) or of a chunk.
  void Records(const std::uint8_t* p, std::uint64_t n, bool top_level) {
    Fields f{p, n};
    while (f.left > 0) {
      std::uint8_t op = 0;
      std::uint64_t len = 0;
      if (!f.Int(&op) || !f.Int(&len) || len > f.left) {
        if (!top_level) throw InputError(path_ + ": corrupt MCAP chunk: a record runs past the chunk");
        truncated_ = true;  // cut off mid-record: what came before stands
        return;
      }
      const std::uint8_t* body = f.p;
      f.Skip(len);
      if (op == kDataEnd || op == kFooter) return;
      if (op == kSchema) Schema(body, len);
      else if (op == kChannel) ChannelRecord(body, len);
      else if (op == kMessage) Message(body, len);
      else if (op == kChunk && top_level) Chunk(body, len);
    }
  }

  void Bad(const std::string& what) const { throw InputError(path_ + ": corrupt MCAP " + what); }

  void Schema(const std::uint8_t* p, std::uint64_t n) {
    Fields f{p, n};
    std::uint16_t id = 0;
    std::string name, encoding;
    if (!f.Int(&id) || !f.String(&name) || !f.String(&encoding) || !f.SkipPrefixed32()) Bad("schema record");
    schemas_[id] = name;
  }

  void ChannelRecord(const std::uint8_t* p, std::uint64_t n) {
    Fields f{p, n};
    std::uint16_t id = 0;
    Channel ch;
    if (!f.Int(&id) || !f.Int(&ch.schema_id) || !f.String(&ch.topic) || !f.String(&ch.message_encoding) ||
        !f.SkipPrefixed32())
      Bad("channel record");
    const auto s = schemas_.find(ch.schema_id);
    (*topics_)[ch.topic].type = s == schemas_.end() ? "no schema" : s->second;
    channels_[id] = std::move(ch);
  }

  void Chunk(const std::uint8_t* p, std::uint64_t n) {
    Fields f{p, n};
    std::uint64_t start = 0, end = 0, size = 0, records = 0;
    std::uint32_t crc = 0;
    std::string compression;
    if (!f.Int(&start) || !f.Int(&end) || !f.Int(&size) || !f.Int(&crc) || !f.String(&compression) ||
        !f.Int(&records) || records > f.left)
      Bad("chunk record");
    if (size > kMaxChunkBytes)
      Bad("chunk: " + std::to_string(size) + " bytes uncompressed, above the limit of 1 GiB");
    std::string why;
    std::vector<std::uint8_t> inner;
    if (!Decompress(compression, f.p, records, size, &inner, &why)) Bad("chunk: " + why);
    Records(inner.data(), inner.size(), /*top_level=*/false);
  }

  void Message(const std::uint8_t* p, std::uint64_t n) {
    Fields f{p, n};
    std::uint16_t channel = 0;
    std::uint32_t sequence = 0;
    std::uint64_t log_time = 0, publish_time = 0;
    if (!f.Int(&channel) || !f.Int(&sequence) || !f.Int(&log_time) || !f.Int(&publish_time)) Bad("message record");
    const auto ch = channels_.find(channel);
    if (ch == channels_.end()) Bad("message record: channel " + std::to_string(channel) + " was never declared");
    ++(*topics_)[ch->second.topic].messages;
    if (opt_.topic.empty() || ch->second.topic != opt_.topic) return;
    ++report_->messages_in_topic;
    if (opt_.max_messages > 0 && report_->messages >= opt_.max_messages) return;
    const auto s = schemas_.find(ch->second.schema_id);
    const std::string type = s == schemas_.end() ? "no schema" : s->second;
    if (type != kPointCloud2 || ch->second.message_encoding != "cdr")
      throw InputError(path_ + ": topic '" + opt_.topic + "' carries " + type + " (" + ch->second.message_encoding +
                       "), not sensor_msgs/msg/PointCloud2 in CDR; " + ListTopics(*topics_));
    const std::string source = path_ + " (message " + std::to_string(report_->messages) + ")";
    PointCloud2View view;
    std::string frame_id;
    if (!ParseCdrPointCloud2(f.p, f.left, &view, &frame_id))
      throw InputError(source + ": not a well-formed CDR PointCloud2 (a length runs past the message)");
    CheckPointBudget(static_cast<std::int64_t>(out_->points.size()) +
                         static_cast<std::int64_t>(static_cast<std::uint64_t>(view.width) * view.height),
                     opt_.max_points, path_);
    if (out_->points.empty()) report_->organized = view.height > 1;
    report_->fields.clear();
    AppendPointCloud2(view, opt_.T_fixed, opt_, source, out_, report_);
    ++report_->messages;
  }

  const std::string& path_;
  const ReadOptions& opt_;
  ReadReport* report_;
  Cloud* out_;
  std::map<std::uint16_t, std::string> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  TopicCounts* topics_;
  bool truncated_{false};
};

std::vector<std::uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path + ": cannot open");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    throw InputError(path + ": read error");
  return bytes;
}

}  // namespace

Cloud ReadMcap(const std::vector<std::string>& paths, const ReadOptions& opt, ReadReport* report) {
  report->format = "mcap";
  Cloud out;
  TopicCounts topics;
  for (const std::string& path : paths) {
    McapReader reader(path, opt, report, &out, &topics);
    reader.Read(ReadBytes(path));
    if (reader.truncated())
      report->warnings.push_back(path + ": cut off mid-record: read up to its last whole record");
  }
  const std::string& name = paths.front();
  if (opt.topic.empty()) throw InputError(name + ": a bag needs a topic (--topic NAME); " + ListTopics(topics));
  if (report->messages_in_topic == 0)
    throw InputError(name + ": no messages on topic '" + opt.topic + "'; " + ListTopics(topics));
  RequireSomePoints(out, *report, name);
  return out;
}

}  // namespace slipnav::perception::internal
