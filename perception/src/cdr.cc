// CDR decoding of the ROS 2 messages a bag's clouds need.

#include "cdr.h"

#include <cstring>

namespace slipnav::perception::internal {
namespace {

// XCDR1: a 4-byte encapsulation header (0x00 0x01 little-endian, 0x00 0x00 big-endian), then the
// fields, each aligned to its size counted from the end of that header.
class Cdr {
 public:
  Cdr(const std::uint8_t* data, std::uint64_t size) : base_(size >= 4 ? data + 4 : data), size_(size >= 4 ? size - 4 : 0) {
    ok_ = size >= 4 && data[0] == 0x00 && (data[1] == 0x00 || data[1] == 0x01);
    big_endian_ = ok_ && data[1] == 0x00;
  }
  bool U8(std::uint8_t* v) {
    if (!ok_ || pos_ >= size_) return ok_ = false;
    *v = base_[pos_++];
    return true;
  }
  template <class T>
  bool Scalar(T* v) {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8);
    pos_ = (pos_ + sizeof(T) - 1) & ~std::uint64_t{sizeof(T) - 1};
    if (!ok_ || pos_ > size_ || size_ - pos_ < sizeof(T)) return ok_ = false;
    unsigned char b[sizeof(T)];
    std::memcpy(b, base_ + pos_, sizeof(T));
    if (big_endian_)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(v, b, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool U32(std::uint32_t* v) { return Scalar(v); }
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
  std::uint64_t left() const { return ok_ ? size_ - pos_ : 0; }

 private:
  const std::uint8_t* base_;
  std::uint64_t size_, pos_{0};
  bool ok_{false}, big_endian_{false};
};

bool Header(Cdr& c, CdrHeader* h) { return c.Scalar(&h->sec) && c.U32(&h->nanosec) && c.String(&h->frame_id); }

}  // namespace

bool ParseCdrPointCloud2(const std::uint8_t* msg, std::uint64_t size, PointCloud2View* out, CdrHeader* header) {
  Cdr c(msg, size);
  std::uint32_t n_fields = 0;
  if (!Header(c, header) || !c.U32(&out->height) || !c.U32(&out->width) || !c.U32(&n_fields) ||
      n_fields > c.left() / 13)  // a field takes ≥ 13 bytes
    return false;
  out->fields.clear();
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

bool ParseCdrTfMessage(const std::uint8_t* msg, std::uint64_t size, std::vector<StampedTransform>* out) {
  Cdr c(msg, size);
  std::uint32_t n = 0;
  // A TransformStamped takes more than 72 bytes: stamp 8, two strings of ≥ 5, seven doubles 56.
  if (!c.U32(&n) || n > c.left() / 72) return false;
  for (std::uint32_t k = 0; k < n; ++k) {
    CdrHeader h;
    StampedTransform t;
    if (!Header(c, &h) || !c.String(&t.child)) return false;
    for (double& v : t.translation)
      if (!c.Scalar(&v)) return false;
    for (double& v : t.rotation_xyzw)
      if (!c.Scalar(&v)) return false;
    if (h.sec < 0) continue;  // before 1970: no time tf2 can hold (ros::Time is unsigned)
    t.parent = std::move(h.frame_id);
    t.sec = static_cast<std::uint32_t>(h.sec);
    t.nsec = h.nanosec;
    out->push_back(std::move(t));
  }
  return true;
}

}  // namespace slipnav::perception::internal

namespace slipnav::perception {

Cloud DecodeCdrPointCloud2(const std::uint8_t* data, std::size_t size, const Eigen::Isometry3d& T,
                           const ReadOptions& options, const std::string& source, ReadReport* report) {
  PointCloud2View view;
  internal::CdrHeader header;
  if (!internal::ParseCdrPointCloud2(data, size, &view, &header))
    throw InputError(source + ": not a well-formed CDR PointCloud2 (a length runs past the message)");
  return DecodePointCloud2(view, T, options, source, report);
}

}  // namespace slipnav::perception
