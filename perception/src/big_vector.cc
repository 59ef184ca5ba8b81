// The block pool of the large internal arrays.

#include "big_vector.h"

#include <algorithm>
#include <iterator>

namespace slipnav::perception::internal {

BlockPool*& BlockPool::Active() {
  thread_local BlockPool* active = nullptr;
  return active;
}

void BlockPool::Deactivate() {
  lent_.clear();
  lent_bytes_ = 0;
  if (Active() == this) Active() = nullptr;
}

void* BlockPool::Allocate(std::size_t bytes, bool huge) {
  void* p = nullptr;
  std::size_t size = bytes;
  const auto it = kept_.lower_bound(bytes);
  if (it != kept_.end() && it->first <= 2 * bytes) {
    p = it->second;
    size = it->first;
    kept_bytes_ -= size;
    kept_.erase(it);
  } else {
    // Fresh memory: first give back kept blocks (the largest first) that would take the pool
    // beyond its live peak.
    const std::size_t bound = std::max(peak_lent_bytes_, lent_bytes_ + bytes);
    while (!kept_.empty() && kept_bytes_ + lent_bytes_ + bytes > bound) {
      const auto largest = std::prev(kept_.end());
      kept_bytes_ -= largest->first;
      std::free(largest->second);
      kept_.erase(largest);
    }
    if (huge) {
      p = HugePageAllocator<char>::AllocateHuge(bytes);
    } else {
      p = std::malloc(bytes);
      if (!p) throw std::bad_alloc();
    }
  }
  try {
    lent_[p] = size;
  } catch (...) {  // no memory for the entry: the block is not lent
    std::free(p);
    throw;
  }
  lent_bytes_ += size;
  peak_lent_bytes_ = std::max(peak_lent_bytes_, lent_bytes_);
  return p;
}

bool BlockPool::Deallocate(void* p) {
  const auto it = lent_.find(p);
  if (it == lent_.end()) return false;
  const std::size_t size = it->second;
  lent_.erase(it);
  lent_bytes_ -= size;
  try {
    kept_.emplace(size, p);
    kept_bytes_ += size;
  } catch (...) {  // no memory for the entry: the block goes back to the heap
    std::free(p);
  }
  return true;
}

void BlockPool::Release() {
  for (const auto& [size, p] : kept_) std::free(p);
  kept_.clear();
  kept_bytes_ = 0;
  peak_lent_bytes_ = 0;
}

}  // namespace slipnav::perception::internal
