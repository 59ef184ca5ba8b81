#pragma once
// Large internal arrays on transparent huge pages. A large cloud's pipeline touches hundreds of MB
// of fresh memory; with 4 KiB pages every first touch is a page fault (about 10 µs each on the VM
// of the README's benchmarks — a quarter of the time of a 4 M-point cloud), with 2 MiB pages 512×
// fewer. Arrays under 4 MiB stay on the ordinary heap.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace slipnav::perception::internal {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kThreshold = std::size_t{4} << 20;
  static constexpr std::size_t kPage = std::size_t{2} << 20;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}  // NOLINT: allocators convert implicitly
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kPage - 1) / kPage * kPage;
    void* p = std::aligned_alloc(kPage, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP the pages stay small
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kThreshold) ::operator delete(p);
    else std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
};

template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

/// For std::vectors of the public API (Cloud::points): reserves n elements, then advises huge
/// pages for the 2 MiB-aligned part of the block before anything touches it (glibc serves a block
/// this large from its own mmap, so the advice reaches only this vector's pages).
template <class V>
void ReserveOnHugePages(V* v, std::size_t n) {
  v->reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const std::size_t bytes = v->capacity() * sizeof(typename V::value_type);
  if (bytes < HugePageAllocator<char>::kThreshold) return;
  constexpr std::size_t kPage = HugePageAllocator<char>::kPage;
  const auto begin = reinterpret_cast<std::uintptr_t>(v->data());
  const std::uintptr_t a = (begin + kPage - 1) / kPage * kPage, e = (begin + bytes) / kPage * kPage;
  if (e > a) madvise(reinterpret_cast<void*>(a), e - a, MADV_HUGEPAGE);
#endif
}

}  // namespace slipnav::perception::internal
