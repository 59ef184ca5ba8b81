#pragma once
// Large internal arrays on transparent huge pages. A large cloud's pipeline touches hundreds of MB
// of fresh memory; with 4 KiB pages every first touch is a page fault (about 10 µs each on the VM
// of the README's benchmarks — a quarter of the time of a 4 M-point cloud), with 2 MiB pages 512×
// fewer. Arrays under 4 MiB stay on the ordinary heap. Within Segmenter::Segment() the blocks come
// from the Segmenter's BlockPool and go back to it, so that the next call finds them mapped.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <new>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "slipnav/common/parallel.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace slipnav::perception::internal {

/// Large blocks kept for reuse by the next Segmenter::Segment() call (the pipeline of a stream of
/// clouds asks for the same arrays every time: without the pool each call faults in and zeroes
/// hundreds of MB of fresh pages). Active on one thread between Activate() and Deactivate(); a block
/// freed while it is active is kept (best fit, for a request up to twice smaller), one freed at any
/// other time goes back to the heap. The blocks lent and kept together stay within the most ever
/// lent at once: a request that no kept block fits first frees kept blocks down to that bound, so
/// that the pool costs no more memory than the pipeline's live peak.
class BlockPool {
 public:
  BlockPool() = default;
  BlockPool(const BlockPool&) = delete;
  BlockPool& operator=(const BlockPool&) = delete;
  ~BlockPool() { Release(); }

  /// This thread's active pool, or nullptr.
  static BlockPool*& Active();
  void Activate() { Active() = this; }
  /// Forgets the blocks still lent (they return to the heap when freed).
  void Deactivate();

  /// bytes: a multiple of the page size; fresh blocks on huge pages where `huge`, else from the heap.
  void* Allocate(std::size_t bytes, bool huge = true);
  /// true when `p` was lent by this pool in this activation (then it is kept).
  bool Deallocate(void* p);
  void Release();
  std::size_t KeptBytes() const { return kept_bytes_; }

 private:
  std::multimap<std::size_t, void*> kept_;      // size → block
  std::unordered_map<void*, std::size_t> lent_;  // block → size
  std::size_t kept_bytes_{0};
  std::size_t lent_bytes_{0};
  std::size_t peak_lent_bytes_{0};  // the most lent at once, over every activation
};

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kThreshold = std::size_t{4} << 20;
  static constexpr std::size_t kPage = std::size_t{2} << 20;
  /// From this size up, an array below kThreshold comes from the active pool too (in pages of
  /// 4 KiB, from the heap): else a stream of small scans frees a few MB of such arrays at the end
  /// of every call, glibc hands the top of its heap back to the kernel, and the next call faults
  /// it in again (a third of an HDL-32 scan's stream when no larger cloud has raised glibc's
  /// thresholds before). Not inside ParallelFor's items, whose share the calling thread takes
  /// varies from call to call: the pool then keeps the same blocks every call.
  static constexpr std::size_t kPooledFrom = std::size_t{64} << 10;
  static constexpr std::size_t kSmallPage = std::size_t{4} << 10;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}  // NOLINT: allocators convert implicitly
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    BlockPool* pool = BlockPool::Active();
    if (bytes < kThreshold) {
      if (pool && bytes >= kPooledFrom && !slipnav::InsideParallelItem())
        return static_cast<T*>(pool->Allocate((bytes + kSmallPage - 1) / kSmallPage * kSmallPage, false));
      void* p = std::malloc(bytes);
      if (!p) throw std::bad_alloc();
      return static_cast<T*>(p);
    }
    const std::size_t rounded = (bytes + kPage - 1) / kPage * kPage;
    if (pool) return static_cast<T*>(pool->Allocate(rounded));
    return static_cast<T*>(AllocateHuge(rounded));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    // Every block is the heap's (malloc or aligned_alloc): one the pool lent goes back to it.
    BlockPool* pool = BlockPool::Active();
    if (!pool || n * sizeof(T) < kPooledFrom || !pool->Deallocate(p)) std::free(p);
  }
  /// A 2 MiB-aligned block advised onto huge pages. @throws std::bad_alloc
  static void* AllocateHuge(std::size_t rounded) {
    void* p = std::aligned_alloc(kPage, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP the pages stay small
#endif
    return p;
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
};

template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

/// n elements from the same allocator, left uninitialised: scratch that is written before it is
/// read (a BigVector of n zeroes what it allocates, which for a scan's sort entries costs as much as
/// the pass that fills them).
template <class T>
class BigBuffer {
  static_assert(std::is_trivially_default_constructible_v<T> && std::is_trivially_destructible_v<T>);

 public:
  explicit BigBuffer(std::size_t n) : n_(n), p_(n > 0 ? HugePageAllocator<T>().allocate(n) : nullptr) {}
  ~BigBuffer() {
    if (p_) HugePageAllocator<T>().deallocate(p_, n_);
  }
  BigBuffer(const BigBuffer&) = delete;
  BigBuffer& operator=(const BigBuffer&) = delete;
  T* data() { return p_; }
  const T* data() const { return p_; }
  std::size_t size() const { return n_; }

 private:
  std::size_t n_;
  T* p_;
};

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
