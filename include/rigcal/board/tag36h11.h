// The tag36h11 code book: the 587 codes of the family every AprilGrid uses and their bit
// layout, read once from apriltag 3's family table (immutable, shared by all threads). The
// detector decodes against it and the renderer prints from it, so both use the same table.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace rigcal {

class Tag36h11Codes {
 public:
  static const Tag36h11Codes& Get();

  int NumCodes() const { return static_cast<int>(codes_.size()); }
  int NumBits() const { return static_cast<int>(bit_x_.size()); }
  uint64_t Code(int id) const { return codes_[id]; }
  // Cell of bit i (i = 0 is the code's most significant bit) in the 6x6 data
  // area: column x (left to right) and row y (top to bottom, as printed), 0..5.
  int BitX(int i) const { return bit_x_[i]; }
  int BitY(int i) const { return bit_y_[i]; }
  // The data bits of code `id` as apriltag prints the upright tag: bits[row * 6 + col],
  // row 0 at the top, col 0 at the left, true = white. CheckError for an id outside 0..586.
  std::vector<bool> Bits(int id) const;

  // Codes are at least 11 bits apart, also after quarter turns of the tag
  // (checked for apriltag's tag36h11 table): a code within this distance of
  // a word is its unique nearest.
  static constexpr int kUniqueRadius = 5;

  // Id of the code nearest `word` in Hamming distance (ties: lowest id).
  void Nearest(uint64_t word, int* id, int* hamming) const;
  // Id of the code equal to `word`, or -1.
  int Find(uint64_t word) const;
  static int Hamming(uint64_t a, uint64_t b) {
    // Bit count by SWAR (inlined; __builtin_popcountll is a libgcc call
    // without -mpopcnt, and Nearest() runs it for every code).
    uint64_t x = a ^ b;
    x = x - ((x >> 1) & 0x5555555555555555ULL);
    x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
    x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
    return static_cast<int>((x * 0x0101010101010101ULL) >> 56);
  }

 private:
  Tag36h11Codes();
  std::vector<uint64_t> codes_;
  std::vector<std::pair<uint64_t, int>> sorted_;  // (code, id) by code
  std::vector<int> bit_x_, bit_y_;
};

}  // namespace rigcal
