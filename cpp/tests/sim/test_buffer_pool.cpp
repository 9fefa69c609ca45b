// The result buffer pool (buffer_pool.hpp) accounts the true size of every buffer: a buffer
// reused for a smaller request comes back with its own size, the cached bytes never exceed
// the cap under a randomised acquire/release sequence, and every buffer is as large as
// asked (written end to end, so AddressSanitizer would see a short one).
#include "check.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "minimax_track/sim/buffer_pool.hpp"

namespace {

constexpr std::size_t kD = sizeof(double);

struct Lent {
  double* p;
  std::size_t count;  // requested
  std::size_t bytes;  // true size, as the pool's lent_bytes() grew by it
};

void fill(double* p, std::size_t count) { std::memset(p, 0, count * kD); }

// A randomised sequence of acquire/release of sizes from 1 to 2e5 doubles (log-uniform,
// as simulations of N = 1..2e5 steps ask), with up to 8 buffers lent at once.
void random_sequence(mt::BufferPool& pool, unsigned seed, int ops, bool check_each) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> log_size(0.0, std::log(2e5));
  std::vector<Lent> lent;
  for (int k = 0; k < ops; ++k) {
    const bool give = lent.size() == 8 || (!lent.empty() && rng() % 2);
    if (give) {
      const std::size_t i = rng() % lent.size();
      const std::size_t before = pool.lent_bytes();
      pool.release(lent[i].p);
      if (check_each) CHECK(before - pool.lent_bytes() == lent[i].bytes);
      lent[i] = lent.back();
      lent.pop_back();
    } else {
      const std::size_t count = std::size_t(std::exp(log_size(rng)));
      const std::size_t before = pool.lent_bytes();
      double* p = pool.acquire(count);
      const std::size_t bytes = pool.lent_bytes() - before;
      fill(p, count);
      if (check_each) {
        // A fresh buffer of count, or a cached one of [count, 5/4 count].
        CHECK(bytes >= count * kD && bytes <= (count + count / 4) * kD);
        for (const Lent& l : lent) CHECK(l.p != p);
      }
      lent.push_back(Lent{p, count, bytes});
    }
    if (check_each) CHECK(pool.cached_bytes() <= pool.capacity());
  }
  for (const Lent& l : lent) pool.release(l.p);
}

}  // namespace

MT_TEST_MAIN {
  // The bug this guards against: a buffer reused for a smaller request was cached again
  // with the smaller size, so the pool held more than it accounted.
  {
    mt::BufferPool pool(std::size_t(1) << 20);
    double* a = pool.acquire(1000);
    pool.release(a);
    CHECK(pool.cached_bytes() == 1000 * kD);
    double* b = pool.acquire(900);  // within [900, 1125]: the cached buffer
    CHECK(b == a);
    CHECK(pool.cached_bytes() == 0 && pool.lent_bytes() == 1000 * kD);
    fill(b, 900);
    pool.release(b, 900);  // the requested size is not trusted
    CHECK(pool.cached_bytes() == 1000 * kD && pool.lent_bytes() == 0);
    double* c = pool.acquire(1300);  // 1000 < 1300: a new buffer
    CHECK(c != a && pool.cached_bytes() == 1000 * kD);
    pool.release(c);
    CHECK(pool.cached_bytes() == 2300 * kD);
    CHECK(pool.free_cached() == 2300 * kD && pool.cached_bytes() == 0);
  }

  // The cap holds under a randomised sequence; at the end nothing is lent, and freeing the
  // cache returns what it held.
  {
    mt::BufferPool pool(std::size_t(4) << 20);  // about 2.6 of the largest buffers
    random_sequence(pool, 1, 20000, true);
    CHECK(pool.lent_bytes() == 0);
    CHECK(pool.cached_bytes() > 0 && pool.cached_bytes() <= pool.capacity());
    const std::size_t held = pool.cached_bytes();
    CHECK(pool.free_cached() == held && pool.cached_bytes() == 0);
  }

  // The cache is made room for by freeing the least recently released buffers.
  {
    mt::BufferPool pool(3000 * kD);
    double* p[4];
    for (auto& q : p) q = pool.acquire(1000);
    for (auto& q : p) pool.release(q);
    CHECK(pool.cached_bytes() == 3000 * kD);
    double* again[3];
    for (auto& q : again) q = pool.acquire(1000);
    // p[0], released first, was freed; the other three come back (in some order).
    for (auto& q : again) CHECK(q == p[1] || q == p[2] || q == p[3]);
    CHECK(again[0] != again[1] && again[1] != again[2] && again[0] != again[2]);
    for (auto& q : again) pool.release(q);

    // A buffer larger than the cap is freed, not cached; shrinking the cap frees buffers.
    double* big = pool.acquire(4000);
    pool.release(big);
    CHECK(pool.cached_bytes() == 3000 * kD);
    pool.set_capacity(1500 * kD);
    CHECK(pool.cached_bytes() == 1000 * kD);
    pool.set_capacity(0);  // caches nothing
    CHECK(pool.cached_bytes() == 0);
    double* q = pool.acquire(10);
    pool.release(q);
    CHECK(pool.cached_bytes() == 0 && pool.lent_bytes() == 0);
  }

  // Null and foreign pointers are ignored (not freed, not cached); size 0 is a valid request.
  {
    mt::BufferPool pool(1 << 20);
    double local[4];
    pool.release(nullptr);
    pool.release(local);
    CHECK(pool.cached_bytes() == 0 && pool.lent_bytes() == 0);
    double* z = pool.acquire(0);
    CHECK(z != nullptr && pool.lent_bytes() == kD);
    pool.release(z);
    CHECK(pool.cached_bytes() == kD);
  }

  // Two threads on one pool (results are freed by whichever thread drops them).
  {
    mt::BufferPool pool(std::size_t(2) << 20);
    std::thread t1([&] { random_sequence(pool, 2, 3000, false); });
    std::thread t2([&] { random_sequence(pool, 3, 3000, false); });
    t1.join();
    t2.join();
    CHECK(pool.lent_bytes() == 0 && pool.cached_bytes() <= pool.capacity());
  }

  std::printf("buffer pool: %s\n", mt_test::failures() ? "FAILED" : "ok");
  return mt_test::report();
}
