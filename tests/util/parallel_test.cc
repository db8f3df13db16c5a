// util/parallel.h: every index runs once whatever the thread count, per-thread state is made
// once per working thread, and the exception of the lowest index is the one rethrown.
#include "rigcal/util/parallel.h"

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace rigcal {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceForAnyThreadCount) {
  for (int threads : {1, 2, 3, 8, 0}) {
    for (int n : {0, 1, 7, 100}) {
      std::vector<int> hits(n, 0);
      ParallelFor(n, threads, [&](int i) { ++hits[i]; });  // each index writes only its slot
      for (int i = 0; i < n; ++i) EXPECT_EQ(hits[i], 1) << "n " << n << " threads " << threads;
    }
  }
}

TEST(ParallelFor, ThreadsForIsBetweenOneAndTheItemCount) {
  EXPECT_EQ(ThreadsFor(5, 2), 2);
  EXPECT_EQ(ThreadsFor(1, 8), 1);
  EXPECT_EQ(ThreadsFor(0, 8), 1);
  EXPECT_GE(ThreadsFor(100, 0), 1);
}

TEST(ParallelFor, StateIsMadeOncePerWorkingThread) {
  constexpr int kN = 200, kThreads = 3;
  std::atomic<int> states{0};
  std::mutex mutex;
  std::set<std::thread::id> ids;
  std::vector<int> owner(kN, -1);
  ParallelForWithState(
      kN, kThreads, [&] { return states++; },
      [&](int& state, int i) {
        owner[i] = state;
        std::lock_guard<std::mutex> lock(mutex);
        ids.insert(std::this_thread::get_id());
      });
  EXPECT_GE(states.load(), 1);
  EXPECT_LE(states.load(), kThreads);
  EXPECT_EQ(static_cast<int>(ids.size()), states.load());  // one state per thread that worked
  for (int i = 0; i < kN; ++i) EXPECT_GE(owner[i], 0) << i;
}

TEST(ParallelFor, RethrowsTheLowestIndexException) {
  for (int threads : {1, 2, 4}) {
    try {
      ParallelFor(50, threads, [](int i) {
        if (i == 3 || i == 40) throw std::runtime_error("index " + std::to_string(i));
      });
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      // Index 3 is handed out before 40 and stops the hand-out, so 40 may never run.
      EXPECT_EQ(std::string(e.what()), "index 3") << threads;
    }
  }
}

TEST(ParallelFor, AFailingStateStopsTheLoopWithItsException) {
  std::atomic<int> bodies{0};
  EXPECT_THROW(ParallelForWithState(
                   10, 2, []() -> int { throw std::invalid_argument("no state"); },
                   [&](int&, int) { ++bodies; }),
               std::invalid_argument);
  EXPECT_EQ(bodies.load(), 0);
}

}  // namespace
}  // namespace rigcal
