#pragma once
// A least-significant-digit radix sort: stable, 11 bits a pass, linear in the count.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace slipnav::perception::internal {

/// Sorts the n elements at `a` stably by bits [first_bit, last_bit) of key(e) (a std::uint64_t),
/// passing them between `a` and `b` (n elements of scratch) and skipping the passes where every key
/// has the same digit; true when the sorted elements end in `b`. (Digits of 11 bits: a count table
/// of 16 KiB stays in the L1 cache, and a 30-bit key takes three passes.)
template <class T, class Key>
bool RadixSortBetween(T* a, T* b, std::size_t n, int first_bit, int last_bit, Key key) {
  constexpr int kBits = 11;
  constexpr std::size_t kDigits = std::size_t{1} << kBits;
  if (n < 2) return false;
  std::vector<std::size_t> count(kDigits + 1);
  bool in_b = false;
  for (int shift = first_bit; shift < last_bit; shift += kBits) {
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t i = 0; i < n; ++i) ++count[((key(a[i]) >> shift) & (kDigits - 1)) + 1];
    bool trivial = false;
    for (std::size_t k = 1; k <= kDigits; ++k) trivial = trivial || count[k] == n;
    if (trivial) continue;
    for (std::size_t k = 1; k <= kDigits; ++k) count[k] += count[k - 1];
    for (std::size_t i = 0; i < n; ++i) b[count[(key(a[i]) >> shift) & (kDigits - 1)]++] = a[i];
    std::swap(a, b);
    in_b = !in_b;
  }
  return in_b;
}

/// Sorts the vector `a` stably by bits [first_bit, last_bit) of key(e). V: a vector-like container.
template <class V, class Key>
void RadixSort(V* a, int first_bit, int last_bit, Key key) {
  if (a->size() < 2) return;
  V b(a->size());
  if (RadixSortBetween(a->data(), b.data(), a->size(), first_bit, last_bit, key)) a->swap(b);
}

}  // namespace slipnav::perception::internal
