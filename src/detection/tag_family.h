// Private: the tag36h11 code book and RAII ownership of apriltag 3's C
// objects (apriltag_family_t, apriltag_detector_t). Only src/detection/ sees
// apriltag.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

struct apriltag_family;
struct apriltag_detector;

namespace rigcal::internal {

// The 587 codes of tag36h11 and their bit layout, read once from apriltag's
// family (immutable, shared by all threads).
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

// Owns one apriltag detector with its own tag36h11 family (apriltag requires
// one family instance per detector). `border_bits` = 1 is the stock family;
// 2 widens the black border by one bit (the tags of Kalibr's AprilGrid).
// Not thread-safe: use one instance per thread.
class ApriltagDetector {
 public:
  struct Detection {
    int id = -1;
    int hamming = 0;
    double decision_margin = 0.0;
    // Corners in OpenCV's pixel convention (apriltag's +0.5 px removed),
    // in apriltag's order: printed bottom-left, bottom-right, top-right,
    // top-left (= AprilGrid corner order k = 0..3).
    double corners[4][2];
  };

  ApriltagDetector(int border_bits, float quad_decimate, int max_hamming);
  ~ApriltagDetector();
  ApriltagDetector(const ApriltagDetector&) = delete;
  ApriltagDetector& operator=(const ApriltagDetector&) = delete;

  // `gray`: 8-bit, row-major with `stride` bytes per row.
  std::vector<Detection> Detect(const uint8_t* gray, int width, int height, int stride);

 private:
  struct FamilyDeleter {
    void operator()(apriltag_family* family) const;
  };
  struct DetectorDeleter {
    void operator()(apriltag_detector* detector) const;
  };
  // Destruction order matters: the detector (declared last) goes first.
  std::unique_ptr<apriltag_family, FamilyDeleter> family_;
  std::unique_ptr<apriltag_detector, DetectorDeleter> detector_;
};

}  // namespace rigcal::internal
