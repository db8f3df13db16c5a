// Seeded random numbers. rigcal never seeds from the clock: every run with the
// same seed gives the same numbers on every platform (std::mt19937_64 is fully
// specified; we avoid std::normal_distribution, whose algorithm is not).
#pragma once

#include <cstdint>
#include <random>

namespace rigcal {

class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal by the Box-Muller transform (platform independent).
  double Normal();
  // Normal with standard deviation sigma.
  double Normal(double sigma) { return sigma * Normal(); }
  uint64_t Next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace rigcal
