#pragma once
// A least-significant-digit radix sort: stable, 11 bits a pass, linear in the count.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace slipnav::perception::internal {

/// Sorts `a` stably by bits [first_bit, last_bit) of key(e) (a std::uint64_t), skipping the passes
/// where every key has the same digit. V: a vector-like container. (Digits of 11 bits: a count
/// table of 16 KiB stays in the L1 cache, and a 30-bit key takes three passes.)
template <class V, class Key>
void RadixSort(V* a, int first_bit, int last_bit, Key key) {
  constexpr int kBits = 11;
  constexpr std::size_t kDigits = std::size_t{1} << kBits;
  if (a->size() < 2) return;
  V b(a->size());
  std::vector<std::size_t> count(kDigits + 1);
  for (int shift = first_bit; shift < last_bit; shift += kBits) {
    std::fill(count.begin(), count.end(), 0);
    for (const auto& e : *a) ++count[((key(e) >> shift) & (kDigits - 1)) + 1];
    bool trivial = false;
    for (std::size_t k = 1; k <= kDigits; ++k) trivial = trivial || count[k] == a->size();
    if (trivial) continue;
    for (std::size_t k = 1; k <= kDigits; ++k) count[k] += count[k - 1];
    for (const auto& e : *a) b[count[(key(e) >> shift) & (kDigits - 1)]++] = e;
    a->swap(b);
  }
}

}  // namespace slipnav::perception::internal
