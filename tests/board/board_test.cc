#include "rigcal/board/board.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "rigcal/util/error.h"

namespace rigcal {
namespace {

constexpr double kTol = 1e-12;

void ExpectPoint(const Board& board, int corner_id, double x, double y) {
  ASSERT_TRUE(board.HasCorner(corner_id)) << "corner " << corner_id;
  const Eigen::Vector3d& p = board.CornerPoint(corner_id);
  EXPECT_NEAR(p.x(), x, kTol) << "corner " << corner_id;
  EXPECT_NEAR(p.y(), y, kTol) << "corner " << corner_id;
  EXPECT_EQ(p.z(), 0.0) << "corner " << corner_id;
}

// Expects `fn` to throw InputError with this field and a message containing `text`.
template <typename Fn>
void ExpectInputError(Fn fn, const std::string& field, const std::string& text) {
  try {
    fn();
    ADD_FAILURE() << "no InputError for field " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

AprilGridParams Euroc() {
  AprilGridParams p;
  p.tag_rows = 6;
  p.tag_cols = 6;
  p.tag_size = 0.088;
  p.tag_spacing = 0.3;
  return p;
}

TEST(AprilGrid, CornersMatchHandComputedValues) {
  const Board board = MakeAprilGrid(Euroc());
  EXPECT_TRUE(board.IsAprilGrid());
  EXPECT_EQ(board.NumTags(), 36);
  EXPECT_EQ(board.NumCorners(), 144);
  // pitch = s + g = 0.088 + 0.3 * 0.088 = 0.1144
  ExpectPoint(board, 0, 0.0, 0.0);             // tag 0, bottom-left
  ExpectPoint(board, 1, 0.088, 0.0);           // tag 0, bottom-right
  ExpectPoint(board, 2, 0.088, 0.088);         // tag 0, top-right
  ExpectPoint(board, 3, 0.0, 0.088);           // tag 0, top-left
  ExpectPoint(board, 4 * 1 + 0, 0.1144, 0.0);  // tag 1 = row 0, col 1
  ExpectPoint(board, 4 * 6 + 0, 0.0, 0.1144);  // tag 6 = row 1, col 0
  ExpectPoint(board, 4 * 6 + 1, 0.088, 0.1144);
  ExpectPoint(board, 4 * 7 + 3, 0.1144, 0.2024);  // tag 7 = row 1, col 1, top-left
  ExpectPoint(board, 4 * 35 + 2, 0.66, 0.66);     // last tag, top-right = board extent
  EXPECT_FALSE(board.HasCorner(144));
  EXPECT_FALSE(board.HasCorner(-1));
  EXPECT_NEAR(board.Size().x(), 0.66, kTol);
  EXPECT_NEAR(board.Size().y(), 0.66, kTol);
  const Eigen::Vector3d center = board.TagCenter(7);
  EXPECT_NEAR(center.x(), 0.1144 + 0.044, kTol);
  EXPECT_NEAR(center.y(), 0.1144 + 0.044, kTol);
  EXPECT_EQ(board.TagRow(13), 2);
  EXPECT_EQ(board.TagCol(13), 1);
  EXPECT_EQ(board.TagIdOfCorner(4 * 13 + 2), 13);
  const std::array<int, 4> ids = board.TagCornerIds(5);
  EXPECT_EQ(ids, (std::array<int, 4>{20, 21, 22, 23}));
}

TEST(AprilGrid, CornersAreCounterClockwise) {
  const Board board = MakeAprilGrid(Euroc());
  for (int tag = 0; tag < board.NumTags(); ++tag) {
    const std::array<int, 4> ids = board.TagCornerIds(tag);
    // Signed area of the quad > 0 <=> counter-clockwise with x right, y up.
    double area = 0.0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& a = board.CornerPoint(ids[k]);
      const Eigen::Vector3d& b = board.CornerPoint(ids[(k + 1) % 4]);
      area += a.x() * b.y() - b.x() * a.y();
    }
    EXPECT_NEAR(0.5 * area, 0.088 * 0.088, 1e-12) << "tag " << tag;
  }
}

TEST(AprilGrid, TagIdOffsetShiftsTagAndCornerIds) {
  AprilGridParams p = Euroc();
  p.tag_rows = 3;
  p.tag_cols = 4;
  p.tag_id_offset = 36;
  const Board board = MakeAprilGrid(p, 1);
  EXPECT_EQ(board.id(), 1);
  EXPECT_EQ(board.FirstTagId(), 36);
  EXPECT_EQ(board.LastTagId(), 47);
  EXPECT_FALSE(board.HasTag(35));
  EXPECT_TRUE(board.HasTag(36));
  EXPECT_TRUE(board.HasTag(47));
  EXPECT_FALSE(board.HasTag(48));
  EXPECT_FALSE(board.HasCorner(0));
  ExpectPoint(board, 4 * 36, 0.0, 0.0);
  // tag 41 = local 5 = row 1, col 1
  EXPECT_EQ(board.TagRow(41), 1);
  EXPECT_EQ(board.TagCol(41), 1);
  ExpectPoint(board, 4 * 41 + 1, 0.1144 + 0.088, 0.1144);
  EXPECT_EQ(board.corners().begin()->first, 144);
  EXPECT_EQ(board.corners().rbegin()->first, 4 * 47 + 3);
}

TEST(AprilGrid, RejectsInvalidParameters) {
  auto with = [](auto edit) {
    AprilGridParams p = Euroc();
    edit(p);
    return [p] { MakeAprilGrid(p); };
  };
  ExpectInputError(with([](AprilGridParams& p) { p.tag_rows = 1; }), "tagRows", "is 1");
  ExpectInputError(with([](AprilGridParams& p) { p.tag_cols = 0; }), "tagCols", "from 2");
  ExpectInputError(with([](AprilGridParams& p) { p.tag_size = 0.0; }), "tagSize", "positive");
  ExpectInputError(with([](AprilGridParams& p) { p.tag_size = -0.1; }), "tagSize", "-0.1");
  ExpectInputError(with([](AprilGridParams& p) { p.tag_size = std::nan(""); }), "tagSize",
                   "positive");
  ExpectInputError(with([](AprilGridParams& p) { p.tag_spacing = 0.0; }), "tagSpacing", "positive");
  ExpectInputError(with([](AprilGridParams& p) { p.tag_id_offset = -1; }), "tagIdOffset", ">= 0");
  ExpectInputError(with([](AprilGridParams& p) { p.tag_id_offset = 560; }), "tagRows", "586");
  ExpectInputError([] { MakeAprilGrid(Euroc(), -2); }, "id", "-2");
  // The largest grid that fits tag36h11 is fine.
  AprilGridParams p = Euroc();
  p.tag_id_offset = kNumTag36h11Codes - 36;
  EXPECT_NO_THROW(MakeAprilGrid(p));
}

TEST(Checkerboard, CornersMatchHandComputedValues) {
  CheckerboardParams p;
  p.rows = 6;
  p.cols = 8;
  p.row_spacing = 0.04;
  p.col_spacing = 0.05;
  const Board board = MakeCheckerboard(p, 3);
  EXPECT_TRUE(board.IsCheckerboard());
  EXPECT_EQ(board.id(), 3);
  EXPECT_EQ(board.Rows(), 6);
  EXPECT_EQ(board.Cols(), 8);
  EXPECT_EQ(board.NumCorners(), 48);
  ExpectPoint(board, 0, 0.0, 0.0);
  ExpectPoint(board, 1, 0.05, 0.0);  // row 0, col 1: x along columns
  ExpectPoint(board, 8, 0.0, 0.04);  // row 1, col 0: y along rows
  ExpectPoint(board, 9, 0.05, 0.04);
  ExpectPoint(board, 47, 0.35, 0.20);
  EXPECT_EQ(board.CheckerboardCornerId(2, 3), 19);
  EXPECT_NEAR(board.Size().x(), 0.35, kTol);
  EXPECT_NEAR(board.Size().y(), 0.20, kTol);
  EXPECT_FALSE(board.HasTag(0));
  EXPECT_THROW(board.NumTags(), CheckError);
  EXPECT_THROW(board.aprilgrid(), CheckError);
  EXPECT_THROW(board.CheckerboardCornerId(6, 0), CheckError);
  EXPECT_THROW(board.CornerPoint(48), CheckError);
  EXPECT_THROW(MakeAprilGrid(Euroc()).Rows(), CheckError);
}

TEST(Checkerboard, RejectsInvalidParameters) {
  auto with = [](auto edit) {
    CheckerboardParams p;
    edit(p);
    return [p] { MakeCheckerboard(p); };
  };
  ExpectInputError(with([](CheckerboardParams& p) { p.rows = 1; }), "targetRows", "is 1");
  ExpectInputError(with([](CheckerboardParams& p) { p.cols = 100000; }), "targetCols", "1000");
  ExpectInputError(with([](CheckerboardParams& p) { p.row_spacing = 0.0; }), "rowSpacingMeters",
                   "positive");
  ExpectInputError(with([](CheckerboardParams& p) { p.col_spacing = -1.0; }), "colSpacingMeters",
                   "positive");
}

TEST(TargetSet, LooksUpBoardsByTagAndId) {
  AprilGridParams second = Euroc();
  second.tag_id_offset = 36;
  CheckerboardParams checker;
  const TargetSet set(
      {MakeAprilGrid(Euroc(), 0), MakeAprilGrid(second, 5), MakeCheckerboard(checker, 7)});
  EXPECT_EQ(set.NumBoards(), 3);
  EXPECT_EQ(set.FindBoardIndexByTagId(0), 0);
  EXPECT_EQ(set.FindBoardIndexByTagId(35), 0);
  EXPECT_EQ(set.FindBoardIndexByTagId(36), 1);
  EXPECT_EQ(set.FindBoardIndexByTagId(71), 1);
  EXPECT_EQ(set.FindBoardIndexByTagId(72), -1);
  EXPECT_EQ(set.FindBoardByTagId(72), nullptr);
  ASSERT_NE(set.FindBoardByTagId(40), nullptr);
  EXPECT_EQ(set.FindBoardByTagId(40)->id(), 5);
  ASSERT_NE(set.FindBoardById(7), nullptr);
  EXPECT_TRUE(set.FindBoardById(7)->IsCheckerboard());
  EXPECT_EQ(set.FindBoardById(1), nullptr);
  EXPECT_THROW(set.board(3), CheckError);
}

TEST(TargetSet, RejectsDuplicateIdsAndOverlappingTags) {
  AprilGridParams second = Euroc();
  second.tag_id_offset = 35;  // tag 35 is on both boards
  ExpectInputError(
      [&] {
        TargetSet({MakeAprilGrid(Euroc(), 0), MakeAprilGrid(second, 1)});
      },
      "targets[1].tagIdOffset", "overlap");
  second.tag_id_offset = 36;
  ExpectInputError(
      [&] {
        TargetSet({MakeAprilGrid(Euroc(), 2), MakeAprilGrid(second, 2)});
      },
      "targets[1].id", "already used");
  EXPECT_NO_THROW(TargetSet({MakeAprilGrid(Euroc(), 0), MakeAprilGrid(second, 1)}));
}

// Real Kalibr/EuRoC detections carry the board coordinates of every corner:
// ours must agree with them.
TEST(AprilGrid, MatchesEurocCornerCoordinates) {
  const std::filesystem::path dir =
      std::filesystem::path(RIGCAL_SHARED_DATA_DIR) / "euroc_cam_april";
  if (!std::filesystem::is_directory(dir / "cam0")) {
    GTEST_SKIP() << "shared EuRoC data not found at " << dir
                 << " (expected ../shared/data next to the project); skipping";
  }
  const Board board = MakeAprilGrid(Euroc());
  int checked = 0;
  for (const char* cam : {"cam0", "cam1"}) {
    for (const auto& entry : std::filesystem::directory_iterator(dir / cam)) {
      if (entry.path().extension() != ".csv") continue;
      std::ifstream in(entry.path());
      std::string line;
      while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::stringstream fields(line);
        std::string cell;
        std::vector<std::string> cells;
        while (std::getline(fields, cell, ',')) cells.push_back(cell);
        ASSERT_EQ(cells.size(), 12u) << entry.path() << ": " << line;
        const double px = std::stod(cells[7]);
        const double py = std::stod(cells[8]);
        const double pz = std::stod(cells[9]);
        const int tag_id = std::stoi(cells[10]);
        const int k = std::stoi(cells[11]);
        const int corner_id = 4 * tag_id + k;
        ASSERT_TRUE(board.HasCorner(corner_id)) << line;
        const Eigen::Vector3d& p = board.CornerPoint(corner_id);
        // The CSVs print 6 decimals.
        EXPECT_NEAR(p.x(), px, 1e-6) << entry.path() << ": " << line;
        EXPECT_NEAR(p.y(), py, 1e-6) << entry.path() << ": " << line;
        EXPECT_NEAR(p.z(), pz, 1e-6) << entry.path() << ": " << line;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
  std::cout << "checked " << checked << " EuRoC corners\n";
}

}  // namespace
}  // namespace rigcal
