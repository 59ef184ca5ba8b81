// The block pool of the large internal arrays.

#include "big_vector.h"

namespace slipnav::perception::internal {

BlockPool*& BlockPool::Active() {
  thread_local BlockPool* active = nullptr;
  return active;
}

void BlockPool::Deactivate() {
  lent_.clear();
  if (Active() == this) Active() = nullptr;
}

void* BlockPool::Allocate(std::size_t bytes) {
  void* p = nullptr;
  std::size_t size = bytes;
  const auto it = kept_.lower_bound(bytes);
  if (it != kept_.end() && it->first <= 2 * bytes) {
    p = it->second;
    size = it->first;
    kept_bytes_ -= size;
    kept_.erase(it);
  } else {
    p = HugePageAllocator<char>::AllocateHuge(bytes);
  }
  try {
    lent_[p] = size;
  } catch (...) {  // no memory for the entry: the block is not lent
    std::free(p);
    throw;
  }
  return p;
}

bool BlockPool::Deallocate(void* p) {
  const auto it = lent_.find(p);
  if (it == lent_.end()) return false;
  const std::size_t size = it->second;
  lent_.erase(it);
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
}

}  // namespace slipnav::perception::internal
