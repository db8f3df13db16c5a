// Progress of a long stage on stderr: on a terminal one redrawn line
//   "detect [##########          ] 120/240 images, 3 s left"
// and otherwise a plain line at every tenth of the work and at the end. Tick() is
// thread-safe; a disabled Progress prints nothing.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace rigcal {

class Progress {
 public:
  Progress(std::string label, int total, std::string unit, bool enabled);
  // One more item done.
  void Tick();

 private:
  std::string label_, unit_;
  int total_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<int> done_{0};
  std::mutex mutex_;
};

}  // namespace rigcal
