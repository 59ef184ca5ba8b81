// ROS 2 bags in MCAP (ROS 2's default storage since Iron): our own reader of the MCAP records
// (mcap.dev/spec), every length checked against what is left before it is used; chunks
// uncompressed, lz4 (frame format) or zstd.
//  - With a summary (a Statistics record and a Chunk Index for every chunk, as rosbag2's writer
//    leaves), the topics and counts come from it and only the chunks holding a wanted topic in the
//    wanted time are decompressed.
//  - Without one (a bag cut off mid-recording, or a writer that leaves none) every record is
//    scanned, and a cut-off bag is read up to its last whole message, with a warning.

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "byte_reader.h"
#include "readers.h"
#include "ros2_bag.h"

namespace slipnav::perception::internal {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;  // 1 GiB uncompressed; recorders write a few MB

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kDataEnd = 0x0F,
};

using Fields = ByteReader;  // MCAP is little-endian

struct Channel {
  std::uint16_t id{0}, schema_id{0};
  std::string topic, message_encoding;
};

// What the summary says of a chunk: where it is, its time range, the channels in it.
struct ChunkIndex {
  std::uint64_t first_ns{0}, last_ns{0}, offset{0}, length{0};
  std::set<std::uint16_t> channels;  // empty: the writer left no message index (any channel)
};

struct Statistics {
  std::uint64_t messages{0}, first_ns{0}, last_ns{0};
  std::uint32_t chunks{0};
  std::map<std::uint16_t, std::uint64_t> per_channel;
};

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

std::vector<std::uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path + ": cannot open");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    throw InputError(path + ": read error");
  return bytes;
}

// A record visitor: every message with its channel.
using OnMessage = std::function<void(const Channel&, std::uint64_t time_ns, const std::uint8_t*, std::uint64_t)>;

class McapStorage : public Ros2Storage {
 public:
  explicit McapStorage(const std::string& path) : path_(path), file_(ReadBytes(path)) {
    if (file_.size() < 8 || std::memcmp(file_.data(), kMagic, 8) != 0)
      throw InputError(path_ + ": not an MCAP file (no MCAP magic)");
    ReadSummary();
  }

  bool indexed() const override { return stats_.has_value(); }

  void Survey(Ros2Survey* survey) override {
    std::map<std::uint16_t, std::uint64_t> counts;
    std::uint64_t first = std::numeric_limits<std::uint64_t>::max(), last = 0;
    if (stats_) {
      counts = stats_->per_channel;
      if (stats_->messages > 0) first = stats_->first_ns, last = stats_->last_ns;
    } else {
      ScanFile([&](const Channel& ch, std::uint64_t t, const std::uint8_t*, std::uint64_t) {
        ++counts[ch.id];
        first = std::min(first, t);
        last = std::max(last, t);
      });
    }
    for (const auto& [id, ch] : channels_) {
      Ros2Topic& topic = survey->topics[ch.topic];
      topic.type = TypeOf(ch);
      topic.encoding = ch.message_encoding;
      const auto n = counts.find(id);
      if (n != counts.end()) topic.messages += static_cast<std::int64_t>(n->second);
    }
    survey->first_ns = std::min(survey->first_ns, first);
    survey->last_ns = std::max(survey->last_ns, last);
  }

  void Messages(const std::set<std::string>& topics, std::uint64_t begin_ns, std::uint64_t end_ns,
                const Ros2MessageFn& fn) override {
    const OnMessage on = [&](const Channel& ch, std::uint64_t t, const std::uint8_t* data, std::uint64_t size) {
      if (t >= begin_ns && t <= end_ns && topics.count(ch.topic)) fn(ch.topic, t, data, size);
    };
    if (!stats_) return ScanFile(on);
    std::set<std::uint16_t> wanted;
    for (const auto& [id, ch] : channels_)
      if (topics.count(ch.topic)) wanted.insert(id);
    for (const ChunkIndex& c : chunks_) {
      if (c.last_ns < begin_ns || c.first_ns > end_ns) continue;
      if (!c.channels.empty() &&
          std::none_of(wanted.begin(), wanted.end(), [&](std::uint16_t id) { return c.channels.count(id) > 0; }))
        continue;
      Chunk(file_.data() + c.offset + 9, c.length - 9, on);  // past the record's opcode and length
    }
  }

 private:
  std::string TypeOf(const Channel& ch) const {
    const auto s = schemas_.find(ch.schema_id);
    return s == schemas_.end() ? "no schema" : s->second;
  }

  void Bad(const std::string& what) const { throw InputError(path_ + ": corrupt MCAP " + what); }

  // Every record after the magic; a file cut off mid-record ends the scan with a warning.
  void ScanFile(const OnMessage& on) {
    if (Records(file_.data() + 8, file_.size() - 8, /*top_level=*/true, on) && !warned_cut_) {
      warnings.push_back(path_ + ": cut off mid-record: read up to its last whole record");
      warned_cut_ = true;
    }
  }

  // The records of the file (top level) or of a chunk. Returns true when the top level is cut off.
  bool Records(const std::uint8_t* p, std::uint64_t n, bool top_level, const OnMessage& on) {
    Fields f{p, n};
    while (f.left > 0) {
      std::uint8_t op = 0;
      std::uint64_t len = 0;
      if (!f.Int(&op) || !f.Int(&len) || len > f.left) {
        if (!top_level) Bad("chunk: a record runs past the chunk");
        return true;  // cut off mid-record: what came before stands
      }
      const std::uint8_t* body = f.p;
      f.Skip(len);
      if (op == kDataEnd || op == kFooter) return false;
      if (op == kSchema) Schema(body, len);
      else if (op == kChannel) ChannelRecord(body, len);
      else if (op == kMessage) Message(body, len, on);
      else if (op == kChunk && top_level) Chunk(body, len, on);
    }
    return false;
  }

  void Schema(const std::uint8_t* p, std::uint64_t n) {
    Fields f{p, n};
    std::uint16_t id = 0;
    std::string name, encoding;
    if (!f.Int(&id) || !f.String(&name) || !f.String(&encoding) || !f.SkipPrefixed32()) Bad("schema record");
    schemas_[id] = name;
  }

  void ChannelRecord(const std::uint8_t* p, std::uint64_t n) {
    Fields f{p, n};
    Channel ch;
    if (!f.Int(&ch.id) || !f.Int(&ch.schema_id) || !f.String(&ch.topic) || !f.String(&ch.message_encoding) ||
        !f.SkipPrefixed32())
      Bad("channel record");
    channels_[ch.id] = std::move(ch);
  }

  void Chunk(const std::uint8_t* p, std::uint64_t n, const OnMessage& on) {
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
    Records(inner.data(), inner.size(), /*top_level=*/false, on);
  }

  void Message(const std::uint8_t* p, std::uint64_t n, const OnMessage& on) {
    Fields f{p, n};
    std::uint16_t channel = 0;
    std::uint32_t sequence = 0;
    std::uint64_t log_time = 0, publish_time = 0;
    if (!f.Int(&channel) || !f.Int(&sequence) || !f.Int(&log_time) || !f.Int(&publish_time)) Bad("message record");
    const auto ch = channels_.find(channel);
    if (ch == channels_.end()) Bad("message record: channel " + std::to_string(channel) + " was never declared");
    on(ch->second, log_time, f.p, f.left);
  }

  // The summary section, when the footer points at one: schemas, channels, statistics and chunk
  // indexes. The index is used only when it is whole (one Chunk Index per chunk the statistics
  // count, each pointing at a chunk record of the file); otherwise the file is scanned.
  void ReadSummary() {
    constexpr std::uint64_t kFooterRecord = 1 + 8 + 20;
    if (file_.size() < 8 + kFooterRecord + 8 || std::memcmp(file_.data() + file_.size() - 8, kMagic, 8) != 0) return;
    const std::uint64_t footer_at = file_.size() - 8 - kFooterRecord;
    Fields footer{file_.data() + footer_at, kFooterRecord};
    std::uint8_t op = 0;
    std::uint64_t len = 0, summary_at = 0;
    if (!footer.Int(&op) || !footer.Int(&len) || op != kFooter || len != 20 || !footer.Int(&summary_at)) return;
    if (summary_at < 8 || summary_at >= footer_at) return;
    Statistics stats;
    bool have_stats = false;
    std::vector<ChunkIndex> chunks;
    try {
      Fields f{file_.data() + summary_at, footer_at - summary_at};
      while (f.left > 0) {
        if (!f.Int(&op) || !f.Int(&len) || len > f.left) return;
        const std::uint8_t* body = f.p;
        f.Skip(len);
        if (op == kSchema) Schema(body, len);
        else if (op == kChannel) ChannelRecord(body, len);
        else if (op == kStatistics) have_stats = ParseStatistics(body, len, &stats);
        else if (op == kChunkIndex) {
          chunks.emplace_back();
          if (!ParseChunkIndex(body, len, summary_at, &chunks.back())) return;
        }
      }
    } catch (const InputError&) {
      return;  // a corrupt summary: the records themselves are scanned (and judged) instead
    }
    if (!have_stats || chunks.size() != stats.chunks || (stats.chunks == 0 && stats.messages > 0)) return;
    std::sort(chunks.begin(), chunks.end(), [](const ChunkIndex& a, const ChunkIndex& b) { return a.offset < b.offset; });
    stats_ = std::move(stats);
    chunks_ = std::move(chunks);
  }

  static bool ParseStatistics(const std::uint8_t* p, std::uint64_t n, Statistics* s) {
    Fields f{p, n};
    std::uint16_t schemas = 0;
    std::uint32_t channels = 0, attachments = 0, metadata = 0, map_bytes = 0;
    if (!f.Int(&s->messages) || !f.Int(&schemas) || !f.Int(&channels) || !f.Int(&attachments) || !f.Int(&metadata) ||
        !f.Int(&s->chunks) || !f.Int(&s->first_ns) || !f.Int(&s->last_ns) || !f.Int(&map_bytes) ||
        map_bytes > f.left || map_bytes % 10 != 0)
      return false;
    for (std::uint32_t k = 0; k < map_bytes / 10; ++k) {
      std::uint16_t id = 0;
      std::uint64_t count = 0;
      f.Int(&id);
      f.Int(&count);
      s->per_channel[id] += count;
    }
    return true;
  }

  // A Chunk Index whose chunk lies before the summary and is a chunk record of exactly its length.
  bool ParseChunkIndex(const std::uint8_t* p, std::uint64_t n, std::uint64_t summary_at, ChunkIndex* c) const {
    Fields f{p, n};
    std::uint32_t map_bytes = 0;
    if (!f.Int(&c->first_ns) || !f.Int(&c->last_ns) || !f.Int(&c->offset) || !f.Int(&c->length) ||
        !f.Int(&map_bytes) || map_bytes > f.left || map_bytes % 10 != 0)
      return false;
    for (std::uint32_t k = 0; k < map_bytes / 10; ++k) {
      std::uint16_t id = 0;
      std::uint64_t offset = 0;
      f.Int(&id);
      f.Int(&offset);
      c->channels.insert(id);
    }
    if (c->offset < 8 || c->length < 9 || c->offset > summary_at || c->length > summary_at - c->offset) return false;
    std::uint64_t record_len = 0;
    std::memcpy(&record_len, file_.data() + c->offset + 1, 8);
    return file_[c->offset] == kChunk && record_len == c->length - 9;
  }

  std::string path_;
  std::vector<std::uint8_t> file_;
  std::map<std::uint16_t, std::string> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::optional<Statistics> stats_;
  std::vector<ChunkIndex> chunks_;
  bool warned_cut_{false};
};

}  // namespace

std::unique_ptr<Ros2Storage> OpenMcap(const std::string& path) { return std::make_unique<McapStorage>(path); }

}  // namespace slipnav::perception::internal
