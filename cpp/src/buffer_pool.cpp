#include "minimax_track/buffer_pool.hpp"

#include <cstdlib>
#include <new>

namespace mt {

BufferPool& BufferPool::instance() {
  static BufferPool* pool = new BufferPool();  // never destroyed: arrays may outlive statics
  return *pool;
}

double* BufferPool::acquire(std::size_t count) {
  if (count == 0) count = 1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = free_.lower_bound(count);
    if (it != free_.end() && it->first <= count + count / 4) {
      double* p = it->second;
      cached_ -= it->first * sizeof(double);
      free_.erase(it);
      return p;
    }
  }
  void* p = std::malloc(count * sizeof(double));
  if (!p) throw std::bad_alloc();
  return static_cast<double*>(p);
}

void BufferPool::release(double* buffer, std::size_t count) {
  if (!buffer) return;
  if (count == 0) count = 1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Recorded with the size its user asked for, which is at most its true size: safe for
    // any later acquire() of that size or less.
    if (cached_ + count * sizeof(double) <= capacity_) {
      free_.emplace(count, buffer);
      cached_ += count * sizeof(double);
      return;
    }
  }
  std::free(buffer);
}

std::size_t BufferPool::cached_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cached_;
}

void BufferPool::set_capacity(std::size_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  capacity_ = bytes;
  while (cached_ > capacity_ && !free_.empty()) {
    auto it = std::prev(free_.end());
    cached_ -= it->first * sizeof(double);
    std::free(it->second);
    free_.erase(it);
  }
}

BufferPool::~BufferPool() {
  for (auto& kv : free_) std::free(kv.second);
}

}  // namespace mt
