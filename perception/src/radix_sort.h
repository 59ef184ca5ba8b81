#pragma once
// A least-significant-digit radix sort: stable, 8 bits a pass, linear in the count.

#include <cstddef>
#include <cstdint>
#include <utility>

namespace slipnav::perception::internal {

/// Sorts `a` stably by bits [first_bit, 64) of key(e) (a std::uint64_t), skipping the passes where
/// every key has the same byte. V: a vector-like container of T.
template <class V, class Key>
void RadixSort(V* a, int first_bit, Key key) {
  V b(a->size());
  for (int shift = first_bit; shift < 64; shift += 8) {
    std::size_t count[257] = {0};
    for (const auto& e : *a) ++count[((key(e) >> shift) & 0xff) + 1];
    bool trivial = false;
    for (int k = 1; k <= 256; ++k) trivial = trivial || count[k] == a->size();
    if (trivial) continue;
    for (int k = 1; k <= 256; ++k) count[k] += count[k - 1];
    for (const auto& e : *a) b[count[(key(e) >> shift) & 0xff]++] = e;
    a->swap(b);
  }
}

}  // namespace slipnav::perception::internal
