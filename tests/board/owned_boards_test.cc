// ChArUco boards and circle grids (issue 20): rigcal's boards are OpenCV's and Kalibr's,
// id for id, so that a board printed from OpenCV (or Kalibr's target file) is the board
// rigcal calibrates with.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/aruco/charuco.hpp>

#include "rigcal/board/aruco_dictionary.h"
#include "rigcal/board/board.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

// OpenCV's frame has y down from the top-left corner: y_rigcal = squares_y L - y_opencv.
Eigen::Vector3d FromOpenCv(const cv::Point3f& p, double height) {
  return Eigen::Vector3d(p.x, height - p.y, 0.0);
}

TEST(CharucoBoard, CornersAndMarkersAreOpenCvs) {
  for (const auto& [sx, sy, dictionary] :
       {std::tuple<int, int, const char*>{5, 4, "DICT_4X4_50"}, {5, 7, "DICT_6X6_250"},
        {9, 7, "DICT_4X4_50"}, {6, 6, "DICT_5X5_100"}, {3, 3, "DICT_ARUCO_ORIGINAL"}}) {
    SCOPED_TRACE(std::to_string(sx) + "x" + std::to_string(sy));
    CharucoParams p;
    p.squares_x = sx;
    p.squares_y = sy;
    p.square_length = 0.04;
    p.marker_length = 0.03;
    p.dictionary = dictionary;
    const Board board = MakeCharucoBoard(p);
    const cv::Ptr<cv::aruco::CharucoBoard> cv_board = cv::aruco::CharucoBoard::create(
        sx, sy, 0.04f, 0.03f,
        cv::aruco::getPredefinedDictionary(FindArucoDictionary(dictionary)->opencv_id));
    const double height = sy * 0.04;
    ASSERT_EQ(board.NumCorners(), static_cast<int>(cv_board->chessboardCorners.size()));
    for (int id = 0; id < board.NumCorners(); ++id) {
      EXPECT_LT((board.CornerPoint(id) - FromOpenCv(cv_board->chessboardCorners[id], height)).norm(),
                1e-7) << "corner " << id;
    }
    ASSERT_EQ(p.NumMarkers(), static_cast<int>(cv_board->ids.size()));
    for (size_t i = 0; i < cv_board->ids.size(); ++i) {
      const std::array<Eigen::Vector3d, 4> c = board.CharucoMarkerCorners(cv_board->ids[i]);
      for (int k = 0; k < 4; ++k) {
        EXPECT_LT((c[k] - FromOpenCv(cv_board->objPoints[i][k], height)).norm(), 1e-7)
            << "marker " << cv_board->ids[i] << " corner " << k;
      }
      int col = -1, row = -1;
      ASSERT_TRUE(board.CharucoMarkerSquare(cv_board->ids[i], &col, &row));
      EXPECT_EQ(board.CharucoMarkerAt(col, row), cv_board->ids[i]);
    }
  }
}

TEST(CharucoBoard, BadParametersNameTheKey) {
  CharucoParams p;
  p.marker_length = p.square_length;
  try {
    MakeCharucoBoard(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "markerLength");
  }
  p = CharucoParams();
  p.dictionary = "DICT_6X6_25";
  try {
    MakeCharucoBoard(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "dictionary");
    EXPECT_NE(std::string(e.what()).find("DICT_6X6_250"), std::string::npos);
  }
  p = CharucoParams();
  p.squares_x = 12;
  p.squares_y = 10;
  p.dictionary = "DICT_4X4_50";  // 60 markers needed
  try {
    MakeCharucoBoard(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "dictionary");
  }
  p = CharucoParams();
  p.marker_id_offset = 3;
  const Board a = MakeCharucoBoard(p);
  p.marker_id_offset = 19;  // overlaps the first board's ids 3..19
  EXPECT_THROW(TargetSet({a, MakeCharucoBoard(p, 1)}), InputError);
  p.marker_id_offset = 3 + CharucoParams().NumMarkers();
  EXPECT_NO_THROW(TargetSet({a, MakeCharucoBoard(p, 1)}));
  // OpenCV's DICT_6X6_250 is the first 250 codes of DICT_6X6_1000: the same ids clash.
  p.marker_id_offset = 0;
  p.dictionary = "DICT_6X6_1000";
  EXPECT_THROW(TargetSet({a, MakeCharucoBoard(p, 1)}), InputError);
  p.dictionary = "DICT_4X4_50";  // other codes: ids may repeat
  EXPECT_NO_THROW(TargetSet({a, MakeCharucoBoard(p, 1)}));
  EXPECT_EQ(ArucoDictionaryFamily("DICT_6X6_250"), ArucoDictionaryFamily("DICT_6X6_1000"));
  EXPECT_NE(ArucoDictionaryFamily("DICT_6X6_250"), ArucoDictionaryFamily("DICT_ARUCO_ORIGINAL"));
}

TEST(CircleGrid, LayoutsAreKalibrsAndOpenCvs) {
  CircleGridParams p;
  p.rows = 11;
  p.cols = 4;
  p.spacing = 0.02;
  p.asymmetric = true;
  const Board a = MakeCircleGrid(p);
  for (int r = 0; r < p.rows; ++r) {
    for (int c = 0; c < p.cols; ++c) {
      // OpenCV's calibration sample and Kalibr: ((2c + r % 2) s, r s).
      EXPECT_EQ(a.CornerPoint(r * p.cols + c), Eigen::Vector3d((2 * c + r % 2) * 0.02, r * 0.02, 0));
    }
  }
  EXPECT_NEAR(p.NearestDistance(), 0.02 * std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(p.Diameter(), 0.01 * std::sqrt(2.0), 1e-15);
  p.asymmetric = false;
  const Board s = MakeCircleGrid(p);
  EXPECT_EQ(s.CornerPoint(4 * 5 + 3), Eigen::Vector3d(0.06, 0.1, 0));
  EXPECT_EQ(s.Rows(), 11);
  EXPECT_EQ(s.Cols(), 4);
  p.diameter = 0.02;  // touching circles
  try {
    MakeCircleGrid(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "circleDiameterMeters");
  }
}

// How many orderings of a grid look alike in one image (what the detectors flag as
// orientation-ambiguous and fix across views).
TEST(CircleGrid, OrientationSymmetryOfGrids) {
  CircleGridParams p;
  p.rows = 4;
  p.cols = 5;
  p.spacing = 0.03;
  EXPECT_EQ(GridOrientationSymmetry(MakeCircleGrid(p)), 2);
  p.cols = 4;
  EXPECT_EQ(GridOrientationSymmetry(MakeCircleGrid(p)), 4);
  p.asymmetric = true;
  EXPECT_EQ(GridOrientationSymmetry(MakeCircleGrid(p)), 2);
  p.rows = 11;
  EXPECT_EQ(GridOrientationSymmetry(MakeCircleGrid(p)), 1);
}

}  // namespace
}  // namespace rigcal
