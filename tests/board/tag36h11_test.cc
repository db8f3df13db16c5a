// The shared tag36h11 code book (board/tag36h11.h): every code is found back exactly and
// after up to kUniqueRadius flipped bits, the bit layout covers the 6x6 data area once, and
// ids outside the family are refused.
#include "rigcal/board/tag36h11.h"

#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "rigcal/board/board.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

TEST(Tag36h11Codes, HasTheFamilysCodesAndLayout) {
  const Tag36h11Codes& codes = Tag36h11Codes::Get();
  EXPECT_EQ(codes.NumCodes(), kNumTag36h11Codes);
  ASSERT_EQ(codes.NumBits(), 36);
  std::set<std::pair<int, int>> cells;
  for (int i = 0; i < 36; ++i) cells.insert({codes.BitX(i), codes.BitY(i)});
  EXPECT_EQ(cells.size(), 36u);
  EXPECT_EQ(cells.begin()->first, 0);
  EXPECT_EQ(cells.rbegin()->first, 5);
  EXPECT_EQ(&codes, &Tag36h11Codes::Get());  // one table for the process
}

TEST(Tag36h11Codes, FindsEveryCodeExactlyAndNear) {
  const Tag36h11Codes& codes = Tag36h11Codes::Get();
  for (int id = 0; id < codes.NumCodes(); ++id) {
    EXPECT_EQ(codes.Find(codes.Code(id)), id);
    uint64_t word = codes.Code(id);
    for (int b = 0; b < Tag36h11Codes::kUniqueRadius; ++b) word ^= uint64_t{1} << (7 * b);
    int nearest = -1, hamming = -1;
    codes.Nearest(word, &nearest, &hamming);
    EXPECT_EQ(nearest, id);
    EXPECT_EQ(hamming, Tag36h11Codes::kUniqueRadius);
  }
  EXPECT_EQ(codes.Find(0), -1);
}

TEST(Tag36h11Codes, BitsAreTheCodeInPrintOrder) {
  const Tag36h11Codes& codes = Tag36h11Codes::Get();
  for (int id : {0, 1, 100, 586}) {
    const std::vector<bool> bits = codes.Bits(id);
    ASSERT_EQ(bits.size(), 36u);
    uint64_t word = 0;
    for (int i = 0; i < 36; ++i) {
      word = (word << 1) | (bits[codes.BitY(i) * 6 + codes.BitX(i)] ? 1 : 0);
    }
    EXPECT_EQ(word, codes.Code(id)) << id;
  }
  EXPECT_THROW(codes.Bits(-1), CheckError);
  EXPECT_THROW(codes.Bits(kNumTag36h11Codes), CheckError);
}

}  // namespace
}  // namespace rigcal
