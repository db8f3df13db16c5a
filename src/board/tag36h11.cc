#include "rigcal/board/tag36h11.h"

#include <algorithm>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include "rigcal/board/board.h"
#include "rigcal/util/error.h"

namespace rigcal {

const Tag36h11Codes& Tag36h11Codes::Get() {
  static const Tag36h11Codes codes;
  return codes;
}

Tag36h11Codes::Tag36h11Codes() {
  apriltag_family_t* family = tag36h11_create();
  RIGCAL_CHECK(family != nullptr);
  codes_.assign(family->codes, family->codes + family->ncodes);
  // Stock layout: 8 cells at the border (1-bit border), data at 1..6.
  const int border = (static_cast<int>(family->width_at_border) - 6) / 2;
  for (uint32_t i = 0; i < family->nbits; ++i) {
    bit_x_.push_back(static_cast<int>(family->bit_x[i]) - border);
    bit_y_.push_back(static_cast<int>(family->bit_y[i]) - border);
  }
  tag36h11_destroy(family);
  RIGCAL_CHECK_EQ(NumBits(), 36);
  RIGCAL_CHECK_EQ(NumCodes(), kNumTag36h11Codes);
  for (int i = 0; i < NumCodes(); ++i) sorted_.emplace_back(codes_[i], i);
  std::sort(sorted_.begin(), sorted_.end());
}

std::vector<bool> Tag36h11Codes::Bits(int id) const {
  RIGCAL_CHECK(id >= 0 && id < NumCodes()) << "tag id " << id;
  std::vector<bool> bits(36, false);
  const int n = NumBits();
  for (int i = 0; i < n; ++i) {
    if (codes_[id] & (uint64_t{1} << (n - i - 1))) {
      RIGCAL_CHECK(bit_x_[i] >= 0 && bit_x_[i] < 6 && bit_y_[i] >= 0 && bit_y_[i] < 6);
      bits[bit_y_[i] * 6 + bit_x_[i]] = true;
    }
  }
  return bits;
}

void Tag36h11Codes::Nearest(uint64_t word, int* id, int* hamming) const {
  int best = -1, best_d = 1000;
  for (int i = 0; i < NumCodes(); ++i) {
    const int d = Hamming(word, codes_[i]);
    if (d < best_d) {
      best_d = d;
      best = i;
      if (d <= kUniqueRadius) break;  // no other code is as near
    }
  }
  *id = best;
  *hamming = best_d;
}

int Tag36h11Codes::Find(uint64_t word) const {
  auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(word, -1));
  return it != sorted_.end() && it->first == word ? it->second : -1;
}

}  // namespace rigcal
