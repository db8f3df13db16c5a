#include "rigcal/util/progress.h"

#include <unistd.h>

#include <cmath>
#include <iostream>

namespace rigcal {

Progress::Progress(std::string label, int total, std::string unit, bool enabled)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(enabled && total > 0),
      tty_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

void Progress::Tick() {
  const int done = ++done_;
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string eta;
  if (done < total_ && elapsed > 0.5) {
    eta = ", " + std::to_string(static_cast<long>(std::ceil(elapsed * (total_ - done) / done))) +
          " s left";
  }
  if (tty_) {
    const int width = 40, filled = width * done / total_;
    std::cerr << "\r" << label_ << " [" << std::string(filled, '#')
              << std::string(width - filled, ' ') << "] " << done << "/" << total_ << " "
              << unit_ << eta << "\033[K" << std::flush;
    if (done == total_) std::cerr << "\n";
    return;
  }
  const int step = std::max(1, total_ / 10);
  if (done % step == 0 || done == total_) {
    std::cerr << label_ << ": " << done << "/" << total_ << " " << unit_ << eta << "\n";
  }
}

}  // namespace rigcal
