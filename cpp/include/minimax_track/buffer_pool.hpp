// A process-wide pool of large double buffers for trajectories. A long simulation writes
// tens of MB of fresh memory; on first touch the kernel faults in and zeroes every page,
// which costs about a quarter of the run. Results that are dropped return their buffers
// here, so the next run of a similar length writes into memory that is already mapped.
#pragma once

#include <cstddef>
#include <map>
#include <mutex>

namespace mt {

class BufferPool {
 public:
  /// The pool shared by all runs (thread-safe).
  static BufferPool& instance();

  /// A buffer of at least `count` doubles (uninitialised): a cached one of size
  /// [count, 5/4 count] when there is one, else a new allocation. Throws std::bad_alloc.
  double* acquire(std::size_t count);
  /// Returns a buffer of `count` doubles obtained from acquire(count). It is cached while
  /// the pool holds less than capacity() bytes, else freed.
  void release(double* buffer, std::size_t count);

  std::size_t cached_bytes() const;
  std::size_t capacity() const { return capacity_; }
  void set_capacity(std::size_t bytes);  ///< 0 disables caching (and frees the cache)

  ~BufferPool();

 private:
  BufferPool() = default;
  mutable std::mutex mutex_;
  std::multimap<std::size_t, double*> free_;  // by size in doubles
  std::size_t cached_ = 0;                    // bytes
  std::size_t capacity_ = std::size_t(512) << 20;
};

}  // namespace mt
