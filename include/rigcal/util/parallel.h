// ParallelFor: body(i) for i in [0, n) on up to `num_threads` threads.
//
// Work is handed out by an atomic counter; each body writes only its own
// outputs (index i), so results do not depend on the thread count or on the
// scheduling. An exception thrown by a body stops the hand-out; the one of the
// lowest index is rethrown after every thread has joined. num_threads <= 0
// means std::thread::hardware_concurrency().
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace rigcal {

inline int ResolveThreads(int num_threads) {
  return num_threads > 0 ? num_threads
                         : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

template <typename Body>
void ParallelFor(int n, int num_threads, const Body& body) {
  const int threads = std::max(1, std::min(ResolveThreads(num_threads), n));
  if (threads == 1) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<int> next{0};
  std::mutex mutex;
  int error_index = n;
  std::exception_ptr error;
  auto work = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (i < error_index) {
          error_index = i;
          error = std::current_exception();
        }
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace rigcal
