// Single-precision lane arithmetic shared by the corner and edge fits of
// corner_refinement.cc and quad_edge_refinement.cc (private to detection).
#pragma once

#include <cstdint>
#include <cstring>

#if defined(__GNUC__)
#define RIGCAL_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define RIGCAL_ALWAYS_INLINE inline
#endif

namespace rigcal::internal {

// The per-pixel work runs in single precision over kLanes pixels at a time,
// each lane with its own accumulators: the loops vectorise (SSE2 or wider)
// without reassociating any sum, so the result does not depend on the
// vector width. Grey levels, pixel offsets (< 30 px) and the sums over a
// window (< 2000 pixels) need far less than float's 24 bits.
constexpr int kLanes = 8;

// exp(x) for x <= 0 in single precision (inlined, branch-free, vectorisable;
// relative error below 3e-7): x = n ln2 + r with |r| <= ln2 / 2, exp(r) by
// its Taylor series to degree 7, 2^n from the exponent bits. Arguments below
// -87 give exp(-87).
RIGCAL_ALWAYS_INLINE float ExpNonPositive(float x) {
  // max(x, -87) on the bit patterns (for x <= 0 the unsigned pattern grows
  // with |x|): an integer comparison, which the vectoriser if-converts where
  // a float one (that may trap) it does not.
  uint32_t xbits;
  std::memcpy(&xbits, &x, sizeof xbits);
  constexpr uint32_t kMinus87 = 0xC2AE0000u;  // -87.0f
  xbits = xbits < kMinus87 ? xbits : kMinus87;
  std::memcpy(&x, &xbits, sizeof x);
  constexpr float kLog2e = 1.44269504f;
  constexpr float kLn2Hi = 0.693359375f, kLn2Lo = -2.12194440e-4f;
  // Round to nearest by the 1.5 * 2^23 trick; n in [-126, 0].
  constexpr float kShift = 12582912.0f;
  const float shifted = x * kLog2e + kShift;
  const float n = shifted - kShift;
  const float r = (x - n * kLn2Hi) - n * kLn2Lo;
  float e = 1.0f / 5040.0f;
  e = e * r + 1.0f / 720.0f;
  e = e * r + 1.0f / 120.0f;
  e = e * r + 1.0f / 24.0f;
  e = e * r + 1.0f / 6.0f;
  e = e * r + 0.5f;
  e = e * r + 1.0f;
  e = e * r + 1.0f;
  uint32_t bits;
  std::memcpy(&bits, &shifted, sizeof bits);  // low bits: n in two's complement
  bits = (bits + 127u) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return e * scale;
}

// The lane loops are compiled twice on x86-64: for the baseline (SSE2, 4
// floats per instruction) and for AVX2 (8), chosen once by the CPU. Without
// FMA both compute the same numbers.
#if defined(__GNUC__) && defined(__x86_64__)
#define RIGCAL_AVX2_DISPATCH 1
#endif

inline bool UseAvx2() {
#ifdef RIGCAL_AVX2_DISPATCH
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace rigcal::internal
