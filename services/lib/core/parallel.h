// Splitting a loop over [0, n) into contiguous chunks run on a few threads. The kriging engine
// uses it for its passes over cells; callers choose the thread count (the simulation study runs
// several engines side by side with one thread each).
//
//   const int threads = ResolveThreads(options.threads);   // 0: one per hardware thread
//   ParallelFor(rows, threads, 8, [&](size_t begin, size_t end) {  // 8 rows or more a chunk
//     for (size_t row = begin; row < end; ++row) FillRow(row, &layer);  // rows [begin, end)
//   });
//
// Threads are started for each call and joined before it returns (there is no pool), so it
// pays for loops whose work is well above a thread's start-up, a pass over a grid rather than
// a single cell. The body must be safe to run on disjoint ranges at once and must not throw:
// an exception on a worker thread ends the process.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace bionic {

// Number of worker threads for `requested`: itself when positive; 0 (or less) means one per
// hardware thread, and 1 when the hardware does not say.
inline int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

// Calls body(begin, end) on disjoint chunks covering [0, n), on up to `threads` threads (the
// caller's thread included, which runs the first chunk), and returns when every chunk is done.
// No more threads are used than n / min_chunk, so every chunk but the last holds at least
// min_chunk indices (0: no lower bound). With one thread, or n < 2 × min_chunk, body(0, n) runs
// on the caller's thread alone; with n = 0 it does not run.
template <typename Body>
void ParallelFor(size_t n, int threads, size_t min_chunk, const Body& body) {
  const size_t max_workers = min_chunk == 0 ? n : std::max<size_t>(1, n / min_chunk);
  const size_t workers = std::min<size_t>(static_cast<size_t>(std::max(1, threads)), max_workers);
  if (workers <= 1 || n == 0) {
    if (n > 0) body(size_t{0}, n);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  const size_t chunk = (n + workers - 1) / workers;
  for (size_t w = 1; w < workers; ++w) {
    const size_t begin = w * chunk;
    const size_t end = std::min(n, begin + chunk);
    if (begin >= end) break;
    pool.emplace_back([&body, begin, end] { body(begin, end); });
  }
  body(size_t{0}, std::min(n, chunk));
  for (std::thread& t : pool) t.join();
}

}  // namespace bionic
