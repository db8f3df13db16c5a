#include "rigcal/render/board_texture.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <tuple>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>
#include <opencv2/aruco/charuco.hpp>

#include "rigcal/board/aruco_dictionary.h"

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

namespace rigcal {
namespace {

// The printed ChArUco sheet is OpenCV's drawing: sampling the texture at the pixel centres
// of cv::aruco::CharucoBoard::draw's image (120 px per square, no margin) gives the same
// black and white everywhere but within a pixel of an edge.
TEST(BoardTextureTest, CharucoSheetIsOpenCvsDrawing) {
  for (const auto& [sx, sy, dictionary] :
       {std::tuple<int, int, const char*>{5, 4, "DICT_4X4_50"}, {5, 7, "DICT_6X6_250"}}) {
    CharucoParams p;
    p.squares_x = sx;
    p.squares_y = sy;
    p.square_length = 0.04;
    p.marker_length = 0.032;  // 96 px at 120 px per square: bits of 16 (4x4) or 12 (6x6) px
    p.dictionary = dictionary;
    const Board board = MakeCharucoBoard(p);
    const BoardTexture texture = MakeBoardTexture(board, {});
    const int px = 120;  // per square: every edge on a pixel boundary
    const cv::Ptr<cv::aruco::CharucoBoard> cv_board = cv::aruco::CharucoBoard::create(
        sx, sy, 0.04f, 0.032f,
        cv::aruco::getPredefinedDictionary(FindArucoDictionary(dictionary)->opencv_id));
    cv::Mat drawing;
    cv_board->draw(cv::Size(sx * px, sy * px), drawing, 0, 1);
    ASSERT_EQ(drawing.cols, sx * px);
    int compared = 0, differ = 0;
    for (int v = 0; v < drawing.rows; ++v) {
      for (int u = 0; u < drawing.cols; ++u) {
        const double x = (u + 0.5) * 0.04 / px, y = sy * 0.04 - (v + 0.5) * 0.04 / px;
        // Skip pixels within a pixel of an edge (OpenCV rounds the marker bits to pixels).
        const double bit = 0.032 / (ArucoMarkerBitsPerSide(dictionary) + 2);
        auto near_edge = [&](double t, double step, double origin) {
          const double f = (t - origin) / step;
          return std::abs(f - std::round(f)) * step < 0.04 / px;
        };
        const double inset = 0.5 * (0.04 - 0.032);
        const double xs = std::fmod(x, 0.04), ys = std::fmod(y, 0.04);
        if (near_edge(xs, 0.04, 0) || near_edge(ys, 0.04, 0) || near_edge(xs, bit, inset) ||
            near_edge(ys, bit, inset)) {
          continue;
        }
        ++compared;
        const bool white_texture = texture.AlbedoAt(x, y) > 0.5f;
        const bool white_opencv = drawing.at<uint8_t>(v, u) > 127;
        differ += white_texture != white_opencv;
      }
    }
    EXPECT_GT(compared, sx * sy * px * px / 2);
    EXPECT_EQ(differ, 0) << sx << "x" << sy;
  }
}

TEST(BoardTextureTest, CircleGridDiscsAreTheCircles) {
  CircleGridParams p;
  p.rows = 3;
  p.cols = 4;
  p.spacing = 0.03;
  p.diameter = 0.014;
  const Board board = MakeCircleGrid(p);
  const BoardTexture texture = MakeBoardTexture(board, {});
  ASSERT_EQ(texture.discs.size(), 12u);
  const Eigen::Vector3d c = board.CornerPoint(5);
  EXPECT_LT(texture.AlbedoAt(c.x() + 0.0069, c.y()), 0.5f);
  EXPECT_GT(texture.AlbedoAt(c.x() + 0.0071, c.y()), 0.5f);
  EXPECT_GT(texture.AlbedoAt(c.x() + 0.015, c.y() + 0.015), 0.5f);
  EXPECT_TRUE(texture.Contains(-0.007 - 0.029, 0.0));  // one nearest distance of margin
  // Tiny discs far apart: the disc lookup stays at most 1000 buckets a side.
  p.diameter = 1e-6;
  const BoardTexture tiny = MakeBoardTexture(MakeCircleGrid(p), {});
  EXPECT_LE(tiny.disc_buckets_x, 1001);
  EXPECT_LE(tiny.disc_buckets_y, 1001);
  const Eigen::Vector3d q = MakeCircleGrid(p).CornerPoint(5);
  EXPECT_LT(tiny.AlbedoAt(q.x(), q.y()), 0.5f);
  EXPECT_GT(tiny.AlbedoAt(q.x() + 1e-6, q.y()), 0.5f);
}

}  // namespace
}  // namespace rigcal
