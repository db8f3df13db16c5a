#include "rigcal/render/board_texture.h"

#include <algorithm>
#include <cstdlib>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include "rigcal/util/error.h"

namespace rigcal {
namespace {

bool IsBreak(const std::vector<double>& breaks, double v) {
  return std::find(breaks.begin(), breaks.end(), v) != breaks.end();
}

TEST(BoardTextureTest, Tag36h11BitsMatchApriltagImages) {
  apriltag_family_t* family = tag36h11_create();
  for (int id = 0; id < kNumTag36h11Codes; ++id) {
    image_u8_t* image = apriltag_to_image(family, id);  // 10x10: white ring, black border, data
    const std::vector<bool> bits = Tag36h11Bits(id);
    for (int row = 0; row < 6; ++row) {
      for (int col = 0; col < 6; ++col) {
        ASSERT_EQ(image->buf[(row + 2) * image->stride + col + 2] > 0, bits[row * 6 + col])
            << "id " << id << " bit " << row << "," << col;
      }
    }
    free(image->buf);  // image_u8_destroy is not exported by Debian's libapriltag
    free(image);
  }
  tag36h11_destroy(family);
  EXPECT_THROW(Tag36h11Bits(587), CheckError);
}

TEST(BoardTextureTest, KalibrAprilGridLayout) {
  const Board board = MakeAprilGrid(AprilGridParams{});  // 6x6, 0.088 m, 0.3
  const BoardTexture texture = MakeBoardTexture(board, {});
  const double s = 0.088, g = 0.3 * s, bit = s / 10;
  for (const auto& [id, p] : board.corners()) {
    EXPECT_TRUE(IsBreak(texture.x_breaks, p.x())) << id;
    EXPECT_TRUE(IsBreak(texture.y_breaks, p.y())) << id;
  }
  // Sheet: corner squares g outside the tags, then a margin of s / 2.
  EXPECT_DOUBLE_EQ(texture.x_breaks.front(), -g - 0.5 * s);
  EXPECT_DOUBLE_EQ(texture.y_breaks.back(), board.Size().y() + g + 0.5 * s);
  const float black = 0.08f, white = 0.85f;
  // Around tag 7's bottom-left corner: tag border, corner square, white gaps.
  const Eigen::Vector3d c = board.CornerPoint(4 * 7);
  const double e = 0.5 * bit;
  EXPECT_EQ(texture.AlbedoAt(c.x() + e, c.y() + e), black);   // tag border
  EXPECT_EQ(texture.AlbedoAt(c.x() - e, c.y() - e), black);   // corner square
  EXPECT_EQ(texture.AlbedoAt(c.x() + e, c.y() - e), white);   // gap below the tag
  EXPECT_EQ(texture.AlbedoAt(c.x() - e, c.y() + e), white);   // gap left of the tag
  // The board's outer corners have their squares too, then white margin.
  EXPECT_EQ(texture.AlbedoAt(-0.5 * g, -0.5 * g), black);
  EXPECT_EQ(texture.AlbedoAt(-g - e, -g - e), white);
  // Tag 0's data bits: row 0 at the top of the tag (largest y).
  const std::vector<bool> bits = Tag36h11Bits(0);
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 6; ++col) {
      const double x = (2.5 + col) * bit, y = (7.5 - row) * bit;
      EXPECT_EQ(texture.AlbedoAt(x, y), bits[row * 6 + col] ? white : black);
    }
  }
  EXPECT_LT(texture.AlbedoAt(1e3, 0), 0.0f);  // off the sheet
}

TEST(BoardTextureTest, AprilTagFlavourHasOneBitBorderAndNoCornerSquares) {
  const Board board = MakeAprilGrid(AprilGridParams{});
  BoardTextureOptions options;
  options.flavour = BoardFlavour::kAprilTag;
  options.margin = 0.01;
  const BoardTexture texture = MakeBoardTexture(board, options);
  const double s = 0.088, g = 0.3 * s, bit = s / 8;
  EXPECT_DOUBLE_EQ(texture.x_breaks.front(), -0.01);
  const Eigen::Vector3d c = board.CornerPoint(4 * 7);
  EXPECT_EQ(texture.AlbedoAt(c.x() - 0.5 * g, c.y() - 0.5 * g), options.white_albedo);
  const std::vector<bool> bits = Tag36h11Bits(0);
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 6; ++col) {
      EXPECT_EQ(texture.AlbedoAt((1.5 + col) * bit, (6.5 - row) * bit),
                bits[row * 6 + col] ? options.white_albedo : options.black_albedo);
    }
  }
  EXPECT_EQ(texture.AlbedoAt(0.5 * bit, 0.5 * bit), options.black_albedo);  // border
}

TEST(BoardTextureTest, CheckerboardInnerCornersAreSquareCorners) {
  const Board board = MakeCheckerboard(CheckerboardParams{6, 9, 0.03, 0.04});
  BoardTextureOptions options;
  options.margin = 0.02;
  const BoardTexture texture = MakeBoardTexture(board, options);
  for (const auto& [id, p] : board.corners()) {
    EXPECT_TRUE(IsBreak(texture.x_breaks, p.x())) << id;
    EXPECT_TRUE(IsBreak(texture.y_breaks, p.y())) << id;
    const float pp = texture.AlbedoAt(p.x() + 0.001, p.y() + 0.001);
    const float mm = texture.AlbedoAt(p.x() - 0.001, p.y() - 0.001);
    const float pm = texture.AlbedoAt(p.x() + 0.001, p.y() - 0.001);
    EXPECT_EQ(pp, mm);
    EXPECT_NE(pp, pm);
  }
  EXPECT_EQ(texture.AlbedoAt(0.5 * 0.04, 0.5 * 0.03), options.black_albedo);  // square at corner 0
  // 10 x 7 squares plus margin: sheet from -(spacing + margin) to cols * spacing + margin.
  EXPECT_DOUBLE_EQ(texture.x_breaks.front(), -0.04 - 0.02);
  EXPECT_DOUBLE_EQ(texture.x_breaks.back(), 9 * 0.04 + 0.02);
  EXPECT_DOUBLE_EQ(texture.y_breaks.back(), 6 * 0.03 + 0.02);
  EXPECT_EQ(texture.AlbedoAt(-0.05, 0.0), options.white_albedo);  // margin
}

TEST(BoardTextureTest, OptionsAreChecked) {
  BoardTextureOptions options;
  options.white_albedo = 1.5f;
  EXPECT_THROW(options.Check(), InputError);
}

}  // namespace
}  // namespace rigcal
