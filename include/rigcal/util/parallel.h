// rigcal's one worker loop: body(i) for i in [0, n) on up to `num_threads` threads.
//
//   ParallelFor(n, threads, body)                   body(i)
//   ParallelForWithState(n, threads, make, body)    body(state, i), one state per thread
//
// Work is handed out by an atomic counter; each body writes only its own
// outputs (index i), so results do not depend on the thread count or on the
// scheduling. The stateful form is for per-thread resources that are costly to
// build and not safe to share (a detector, a scratch buffer): make() runs once
// on each thread that takes work, before its first index. An exception thrown
// by make() or a body stops the hand-out; the one of the lowest index is
// rethrown after every thread has joined (make()'s counts as that thread's
// first index). num_threads <= 0 means std::thread::hardware_concurrency().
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

// The number of threads ParallelFor uses for n items: at least 1, at most n.
inline int ThreadsFor(int n, int num_threads) {
  return std::max(1, std::min(ResolveThreads(num_threads), n));
}

template <typename MakeState, typename Body>
void ParallelForWithState(int n, int num_threads, const MakeState& make_state,
                          const Body& body) {
  if (n <= 0) return;
  const int threads = ThreadsFor(n, num_threads);
  std::atomic<int> next{0};
  std::mutex mutex;
  int error_index = n;
  std::exception_ptr error;
  auto fail = [&](int i) {
    std::lock_guard<std::mutex> lock(mutex);
    if (i < error_index) {
      error_index = i;
      error = std::current_exception();
    }
    next = n;
  };
  auto work = [&] {
    int i = next++;
    if (i >= n) return;
    try {
      auto state = make_state();
      for (; i < n; i = next++) {
        try {
          body(state, i);
        } catch (...) {
          fail(i);
        }
      }
    } catch (...) {
      fail(i);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

template <typename Body>
void ParallelFor(int n, int num_threads, const Body& body) {
  ParallelForWithState(n, num_threads, [] { return 0; }, [&](int&, int i) { body(i); });
}

}  // namespace rigcal
