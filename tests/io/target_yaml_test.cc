#include "rigcal/io/target_yaml.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

const char* const kKalibrAprilGrid =
    "target_type: 'aprilgrid' #gridtype\n"
    "tagCols: 6               #number of apriltags\n"
    "tagRows: 6               #number of apriltags\n"
    "tagSize: 0.088           #size of apriltag, edge to edge [m]\n"
    "tagSpacing: 0.3          #ratio of space between tags to tagSize\n";

class TargetYamlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir(std::string("target_yaml_") +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    testing::WriteTextFile(path, text);
    return path;
  }
  // Expects reading `text` to fail with one InputError naming the file, the
  // key `field` and containing `text_in_message`.
  void ExpectError(const std::string& text, const std::string& field,
                   const std::string& text_in_message) {
    const std::string path = Write("target.yaml", text);
    try {
      ReadTargetYaml(path);
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), path) << what;
      EXPECT_EQ(e.field(), field) << what;
      EXPECT_NE(what.find(path), std::string::npos) << what;
      if (!field.empty()) {
        EXPECT_NE(what.find("'" + field + "'"), std::string::npos) << what;
      }
      EXPECT_NE(what.find(text_in_message), std::string::npos)
          << "message lacks '" << text_in_message << "': " << what;
    }
  }
  std::string dir_;
};

TEST_F(TargetYamlTest, ReadsKalibrAprilGrid) {
  const TargetSet set = ReadTargetYaml(Write("t.yaml", kKalibrAprilGrid));
  ASSERT_EQ(set.NumBoards(), 1);
  const Board& board = set.board(0);
  ASSERT_TRUE(board.IsAprilGrid());
  EXPECT_EQ(board.id(), 0);
  EXPECT_EQ(board.aprilgrid().tag_rows, 6);
  EXPECT_EQ(board.aprilgrid().tag_cols, 6);
  EXPECT_EQ(board.aprilgrid().tag_size, 0.088);
  EXPECT_EQ(board.aprilgrid().tag_spacing, 0.3);
  EXPECT_EQ(board.FirstTagId(), 0);
  EXPECT_NEAR(board.CornerPoint(4 * 6 + 1).x(), 0.088, 1e-12);
  EXPECT_NEAR(board.CornerPoint(4 * 6 + 1).y(), 0.1144, 1e-12);
}

TEST_F(TargetYamlTest, ReadsYacSpellingAndTheSharedEurocTarget) {
  const TargetSet set =
      ReadTargetYaml(Write("t.yaml",
                           "target_type: aprilgrid\ntag_rows: 4\ntag_cols: 5\ntag_size: 0.05\n"
                           "tag_spacing: 0.25\ntag_id_offset: 100\n"));
  EXPECT_EQ(set.board(0).aprilgrid().tag_rows, 4);
  EXPECT_EQ(set.board(0).aprilgrid().tag_cols, 5);
  EXPECT_EQ(set.board(0).aprilgrid().tag_size, 0.05);
  EXPECT_EQ(set.board(0).aprilgrid().tag_spacing, 0.25);
  EXPECT_EQ(set.board(0).FirstTagId(), 100);

  const std::string shared = std::string(RIGCAL_SHARED_DATA_DIR) + "/euroc_cam_april/target.yaml";
  if (!std::filesystem::exists(shared)) {
    GTEST_SKIP() << "shared EuRoC target.yaml not found at " << shared << "; skipping that part";
  }
  const TargetSet euroc = ReadTargetYaml(shared);
  ASSERT_EQ(euroc.NumBoards(), 1);
  EXPECT_EQ(euroc.board(0).NumTags(), 36);
  EXPECT_EQ(euroc.board(0).aprilgrid().tag_size, 0.088);
  EXPECT_EQ(euroc.board(0).aprilgrid().tag_spacing, 0.3);
}

TEST_F(TargetYamlTest, ReadsCheckerboard) {
  const TargetSet set =
      ReadTargetYaml(Write("t.yaml",
                           "target_type: 'checkerboard'\ntargetCols: 9\ntargetRows: 6\n"
                           "rowSpacingMeters: 0.02423\ncolSpacingMeters: 0.02423\n"));
  const Board& board = set.board(0);
  ASSERT_TRUE(board.IsCheckerboard());
  EXPECT_EQ(board.Rows(), 6);
  EXPECT_EQ(board.Cols(), 9);
  EXPECT_NEAR(board.CornerPoint(10).x(), 0.02423, 1e-15);
  EXPECT_NEAR(board.CornerPoint(10).y(), 0.02423, 1e-15);
}

TEST_F(TargetYamlTest, ReadsMultiBoardList) {
  const TargetSet set = ReadTargetYaml(Write("t.yaml",
                                             "targets:\n"
                                             "  - id: 3\n"
                                             "    target_type: aprilgrid\n"
                                             "    tagCols: 6\n    tagRows: 6\n"
                                             "    tagSize: 0.088\n    tagSpacing: 0.3\n"
                                             "  - id: 4\n"
                                             "    target_type: aprilgrid\n"
                                             "    tagIdOffset: 36\n"
                                             "    tagCols: 4\n    tagRows: 3\n"
                                             "    tagSize: 0.05\n    tagSpacing: 0.3\n"
                                             "  - id: 9\n"
                                             "    target_type: checkerboard\n"
                                             "    targetCols: 8\n    targetRows: 6\n"
                                             "    rowSpacingMeters: 0.04\n"
                                             "    colSpacingMeters: 0.04\n"));
  ASSERT_EQ(set.NumBoards(), 3);
  EXPECT_EQ(set.board(0).id(), 3);
  EXPECT_EQ(set.board(1).id(), 4);
  EXPECT_EQ(set.board(1).FirstTagId(), 36);
  EXPECT_EQ(set.board(1).LastTagId(), 47);
  EXPECT_TRUE(set.board(2).IsCheckerboard());
  EXPECT_EQ(set.FindBoardByTagId(40)->id(), 4);
  EXPECT_EQ(set.FindBoardByTagId(10)->id(), 3);
}

TEST_F(TargetYamlTest, WriteReadRoundTrip) {
  AprilGridParams grid;
  grid.tag_rows = 7;
  grid.tag_cols = 5;
  grid.tag_size = 0.1 / 3.0;  // needs 17 digits
  grid.tag_spacing = 0.3;
  const TargetSet single({MakeAprilGrid(grid)});
  const std::string single_path = dir_ + "/single.yaml";
  WriteTargetYaml(single_path, single);
  const std::string single_text = ReadFileToString(single_path);
  EXPECT_EQ(single_text.find("targets"), std::string::npos) << single_text;  // plain Kalibr form
  const TargetSet single_back = ReadTargetYaml(single_path);
  EXPECT_EQ(single_back.board(0).aprilgrid().tag_size, grid.tag_size);  // bit-exact
  EXPECT_EQ(single_back.board(0).aprilgrid().tag_rows, 7);
  EXPECT_EQ(single_back.board(0).aprilgrid().tag_cols, 5);

  AprilGridParams other = grid;
  other.tag_id_offset = 100;
  CheckerboardParams checker;
  checker.rows = 5;
  checker.cols = 7;
  checker.row_spacing = 0.025;
  checker.col_spacing = 0.03;
  const TargetSet multi(
      {MakeAprilGrid(grid, 0), MakeAprilGrid(other, 1), MakeCheckerboard(checker, 2)});
  const std::string multi_path = dir_ + "/multi.yaml";
  WriteTargetYaml(multi_path, multi);
  const TargetSet back = ReadTargetYaml(multi_path);
  ASSERT_EQ(back.NumBoards(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(back.board(i).id(), multi.board(i).id());
    EXPECT_EQ(back.board(i).type(), multi.board(i).type());
    EXPECT_EQ(back.board(i).corners(), multi.board(i).corners()) << "board " << i;
  }
  EXPECT_EQ(back.board(1).FirstTagId(), 100);
  EXPECT_EQ(back.board(2).checkerboard().col_spacing, 0.03);
}

TEST_F(TargetYamlTest, SyntaxErrorReportsLineAndColumn) {
  ExpectError("target_type: aprilgrid\ntagCols: [6\ntagRows: 6\n", "", "line ");
  ExpectError("target_type: aprilgrid\ntagCols: [6\ntagRows: 6\n", "", "column ");
  ExpectError("", "", "empty");
}

// ChArUco boards (OpenCV's parameter names) and circle grids (Kalibr's circlegrid keys, as
// Kalibr writes them, Python's False included): read, written and read back.
TEST_F(TargetYamlTest, ReadsCharucoAndCircleGridAndRoundTrips) {
  const TargetSet charuco = ReadTargetYaml(Write(
      "charuco.yaml",
      "target_type: 'charuco'\nsquaresX: 5\nsquaresY: 7\nsquareLength: 0.04\n"
      "markerLength: 0.03\ndictionary: DICT_6X6_250\n"));
  ASSERT_TRUE(charuco.board(0).IsCharuco());
  EXPECT_EQ(charuco.board(0).NumCorners(), 24);
  EXPECT_EQ(charuco.board(0).charuco().dictionary, "DICT_6X6_250");
  const TargetSet circles = ReadTargetYaml(Write(
      "circles.yaml",
      "target_type: 'circlegrid'  #gridtype\ntargetCols: 6\ntargetRows: 7\n"
      "spacingMeters: 0.02\nasymmetricGrid: False\n"));
  ASSERT_TRUE(circles.board(0).IsCircleGrid());
  EXPECT_FALSE(circles.board(0).circlegrid().asymmetric);
  EXPECT_EQ(circles.board(0).NumCorners(), 42);
  CharucoParams cp;
  cp.marker_id_offset = 40;
  CircleGridParams gp;
  gp.asymmetric = true;
  gp.diameter = 0.01;
  const TargetSet both({MakeCharucoBoard(cp, 0), MakeCircleGrid(gp, 1)});
  const TargetSet back = ReadTargetYaml(Write("both.yaml", TargetYamlToString(both)));
  ASSERT_EQ(back.NumBoards(), 2);
  EXPECT_EQ(back.board(0).charuco().marker_id_offset, 40);
  EXPECT_EQ(back.board(0).corners(), both.board(0).corners());
  EXPECT_TRUE(back.board(1).circlegrid().asymmetric);
  EXPECT_EQ(back.board(1).circlegrid().diameter, 0.01);
  EXPECT_EQ(back.board(1).corners(), both.board(1).corners());
  for (const TargetSet* set : {&charuco, &circles}) {
    const TargetSet again = ReadTargetYaml(Write("again.yaml", TargetYamlToString(*set)));
    EXPECT_EQ(again.board(0).corners(), set->board(0).corners());
  }
}

TEST_F(TargetYamlTest, RejectsBadCharucoAndCircleGrids) {
  const std::string charuco =
      "target_type: charuco\nsquaresX: 5\nsquaresY: 7\nsquareLength: 0.04\n";
  ExpectError(charuco + "markerLength: 0.03\n", "dictionary", "missing");
  ExpectError(charuco + "markerLength: 0.03\ndictionary: DICT_6x6_250\n", "dictionary",
              "DICT_6X6_250");
  ExpectError(charuco + "markerLength: 0.05\ndictionary: DICT_6X6_250\n", "markerLength",
              "smaller than squareLength");
  ExpectError(charuco + "markerLength: 30\ndictionary: DICT_6X6_250\n", "markerLength",
              "metres");
  ExpectError("target_type: circlegrid\ntargetCols: 6\ntargetRows: 7\nspacingMeters: 0.02\n"
              "circleDiameterMeters: 0.025\n",
              "circleDiameterMeters", "smaller");
  ExpectError("target_type: circlegrid\ntargetCols: 6\ntargetRows: 7\nspacingMeters: 0.02\n"
              "asymmetricGrid: maybe\n",
              "asymmetricGrid", "");
  ExpectError("target_type: circles\n", "target_type", "'circlegrid'");
  ExpectError("target_type: circlegrid\ntargetCols: 6\ntargetRows: 7\nspacingMeters: 0.02\n"
              "circleDiameterMeters: -0.01\n",
              "circleDiameterMeters", "positive");
}

TEST_F(TargetYamlTest, RejectsMissingKeys) {
  ExpectError("target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSpacing: 0.3\n", "tagSize",
              "missing");
  ExpectError("tagCols: 6\ntagRows: 6\ntagSize: 0.1\ntagSpacing: 0.3\n", "target_type", "missing");
  ExpectError(
      "target_type: checkerboard\ntargetCols: 6\nrowSpacingMeters: 0.1\n"
      "colSpacingMeters: 0.1\n",
      "targetRows", "missing");
}

TEST_F(TargetYamlTest, RejectsUnknownKeysAndListsAcceptedOnes) {
  ExpectError(std::string(kKalibrAprilGrid) + "codeOffset: 0\n", "codeOffset", "accepted keys");
  ExpectError(std::string(kKalibrAprilGrid) + "tagsize: 0.1\n", "tagsize", "tagSize");
  // A checkerboard key on an AprilGrid is unknown too.
  ExpectError(std::string(kKalibrAprilGrid) + "rowSpacingMeters: 0.1\n", "rowSpacingMeters",
              "not a key");
}

TEST_F(TargetYamlTest, RejectsBothSpellingsAndDuplicateKeys) {
  ExpectError(std::string(kKalibrAprilGrid) + "tag_size: 0.088\n", "tag_size", "two spellings");
  ExpectError(std::string(kKalibrAprilGrid) + "tagSize: 0.088\n", "tagSize", "twice");
}

TEST_F(TargetYamlTest, RejectsWrongTypes) {
  ExpectError("target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize: big\ntagSpacing: 0.3\n",
              "tagSize", "expected a positive number");
  ExpectError("target_type: aprilgrid\ntagCols: 6.5\ntagRows: 6\ntagSize: 0.1\ntagSpacing: 0.3\n",
              "tagCols", "expected an integer");
  ExpectError("target_type: aprilgrid\ntagCols: 6\ntagRows: [6]\ntagSize: 0.1\ntagSpacing: 0.3\n",
              "tagRows", "a list");
  ExpectError("target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize:\ntagSpacing: 0.3\n",
              "tagSize", "is nothing");
  ExpectError("target_type: [aprilgrid]\n", "target_type",
              "'aprilgrid', 'checkerboard', 'charuco' or 'circlegrid'");
  ExpectError("- target_type: aprilgrid\n", "", "expected a mapping");
}

TEST_F(TargetYamlTest, RejectsBadValues) {
  ExpectError("target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize: -0.088\ntagSpacing: 0.3\n",
              "tagSize", "positive");
  ExpectError("target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize: 0\ntagSpacing: 0.3\n",
              "tagSize", "positive");
  ExpectError("target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize: 0.1\ntagSpacing: 0\n",
              "tagSpacing", "positive");
  ExpectError("target_type: aprilgrid\ntagCols: 1\ntagRows: 6\ntagSize: 0.1\ntagSpacing: 0.3\n",
              "tagCols", "from 2");
  ExpectError(
      "target_type: aprilgrid\ntag_cols: 6\ntag_rows: 1\ntag_size: 0.1\n"
      "tag_spacing: 0.3\n",
      "tag_rows", "from 2");  // the user's spelling is named
  ExpectError("target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize: 0.1\ntagSpacing: .inf\n",
              "tagSpacing", "positive");
  ExpectError(
      "target_type: checkerboard\ntargetCols: 8\ntargetRows: 1\nrowSpacingMeters: 0.1\n"
      "colSpacingMeters: 0.1\n",
      "targetRows", "from 2");
  ExpectError(
      "target_type: checkerboard\ntargetCols: 8\ntargetRows: 6\nrowSpacingMeters: 0.1\n"
      "colSpacingMeters: -0.1\n",
      "colSpacingMeters", "positive");
  ExpectError("target_type: radon\ntargetCols: 8\ntargetRows: 6\n", "target_type",
              "supports 'aprilgrid', 'checkerboard', 'charuco' or 'circlegrid'");
  ExpectError(std::string(kKalibrAprilGrid) + "tagIdOffset: -3\n", "tagIdOffset", ">= 0");
  ExpectError(std::string(kKalibrAprilGrid) + "tagIdOffset: 560\n", "tagRows", "tag36h11");
}

TEST_F(TargetYamlTest, RejectsBadBoardLists) {
  const std::string grid =
      "    target_type: aprilgrid\n    tagCols: 6\n    tagRows: 6\n"
      "    tagSize: 0.088\n    tagSpacing: 0.3\n";
  ExpectError("targets:\n  - id: 0\n" + grid + "  - id: 1\n    tagIdOffset: 30\n" + grid,
              "targets[1].tagIdOffset", "overlap");
  ExpectError("targets:\n  - id: 0\n" + grid + "  - id: 0\n    tagIdOffset: 36\n" + grid,
              "targets[1].id", "already used");
  ExpectError("targets:\n  -\n" + grid, "targets[0].id", "missing");
  ExpectError("targets:\n  - id: 0\n" + grid + "  - id: 1\n    tagIdOffset: 36\n" +
                  "    target_type: aprilgrid\n    tagCols: 6\n    tagRows: 6\n"
                  "    tagSize: zero\n    tagSpacing: 0.3\n",
              "targets[1].tagSize", "expected a positive number");
  ExpectError("targets:\n  - id: -1\n" + grid, "targets[0].id", ">= 0");
  ExpectError("targets: []\n", "targets", "non-empty list");
  ExpectError("targets:\n  id: 0\n", "targets", "non-empty list");
  ExpectError("tagSize: 0.1\ntargets:\n  - id: 0\n" + grid, "tagSize", "next to 'targets'");
}

TEST_F(TargetYamlTest, MissingFileIsAnInputError) {
  const std::string path = dir_ + "/nope.yaml";
  try {
    ReadTargetYaml(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
  }
}

}  // namespace
}  // namespace rigcal

namespace rigcal {
namespace {

TEST_F(TargetYamlTest, TagBorderBitsDefaultsToKalibrAndRoundTrips) {
  EXPECT_EQ(ReadTargetYaml(Write("k.yaml", kKalibrAprilGrid)).board(0).aprilgrid().tag_border_bits,
            2);
  const std::string one = std::string(kKalibrAprilGrid) + "tagBorderBits: 1\n";
  const TargetSet set = ReadTargetYaml(Write("one.yaml", one));
  EXPECT_EQ(set.board(0).aprilgrid().tag_border_bits, 1);
  EXPECT_EQ(ParseTargetYaml(TargetYamlToString(set), "mem").board(0).aprilgrid().tag_border_bits,
            1);
  ExpectError(std::string(kKalibrAprilGrid) + "tagBorderBits: 3\n", "tagBorderBits", "expected 2");
}

}  // namespace
}  // namespace rigcal
