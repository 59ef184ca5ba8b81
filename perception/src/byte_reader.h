#pragma once
// A bounded reader of little-endian records (ROS 1 bags and messages, MCAP): every read checks what
// is left first and fails instead of reading past the end.

#include <cstdint>
#include <cstring>
#include <string>

namespace slipnav::perception::internal {

struct ByteReader {
  const std::uint8_t* p;
  std::uint64_t left;

  template <class T>
  bool Int(T* v) {
    if (left < sizeof(T)) return false;
    std::memcpy(v, p, sizeof(T));  // the formats are little-endian, as the machines Debian targets
    p += sizeof(T);
    left -= sizeof(T);
    return true;
  }
  bool U32(std::uint32_t* v) { return Int(v); }
  bool Skip(std::uint64_t n) {
    if (left < n) return false;
    p += n;
    left -= n;
    return true;
  }
  /// A string of a u32 length and its bytes.
  bool String(std::string* s) {
    std::uint32_t n = 0;
    if (!Int(&n) || n > left) return false;
    s->assign(reinterpret_cast<const char*>(p), n);
    return Skip(n);
  }
  /// Bytes of a u32 length, skipped.
  bool SkipPrefixed32() {
    std::uint32_t n = 0;
    return Int(&n) && Skip(n);
  }
};

}  // namespace slipnav::perception::internal
