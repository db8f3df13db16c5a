// Planar calibration targets: AprilGrids, checkerboards, ChArUco boards and circle
// grids, their corner ids and the corners' 3D coordinates in the board frame.
//
// Board frame and ids (README, "target.yaml"; Kalibr-compatible), all lengths in
// metres, every point has z = 0:
//  - AprilGrid: tag id = tag_id_offset + row * tag_cols + col, tag 0 at the
//    bottom-left. The origin is the bottom-left outer corner of tag 0, x runs
//    along columns, y along rows. With s = tag_size and g = tag_spacing * s,
//    tag (row, col) has its bottom-left corner at (x0, y0) = (col*(s+g), row*(s+g)).
//    Corner id = 4 * tag_id + k, k = 0..3 counter-clockwise from the
//    bottom-left: (x0, y0), (x0+s, y0), (x0+s, y0+s), (x0, y0+s).
//    Tag ids include the offset, so corner ids of different boards in one
//    TargetSet never collide.
//  - Checkerboard: inner corners only; corner id = row * cols + col at
//    (col * col_spacing, row * row_spacing).
//  - ChArUco (OpenCV 4.6's aruco::CharucoBoard: the same corner and marker ids):
//    squares_x x squares_y squares of edge L = square_length. OpenCV's board frame
//    has its origin at the top-left outer corner and y down; rigcal's is mirrored
//    to y up (origin at the bottom-left outer corner, z towards the viewer, as for
//    every rigcal board): y = squares_y L - y_opencv. Inner corner k of OpenCV's
//    row-major order from the top-left, k = r * (squares_x - 1) + x, sits at
//    ((x + 1) L, (squares_y - 1 - r) L). Counting square rows from the top, the
//    top-left square is black and squares alternate; every white square holds one
//    marker, numbered row by row from the top, left to right, from marker_id_offset.
//  - Circle grid (Kalibr's and OpenCV's layouts): circle id = row * cols + col, at
//    (col * s, row * s) on a symmetric grid and at ((2 col + row % 2) * s, row * s)
//    on an asymmetric one, s = spacing. Corners are the circles' centres.
//
// This module has no YAML and no OpenCV; rigcal/io/target_yaml.h reads and
// writes target.yaml files.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

namespace rigcal {

// kPointSet: a planar board known only by its corners' coordinates, as observation CSV
// files give them (`rigcal calibrate --observations DIR` without a target file: a
// detector rigcal does not have). Nothing can be detected or rendered with it.
enum class BoardType { kAprilGrid, kCheckerboard, kCharuco, kCircleGrid, kPointSet };

// "aprilgrid", "checkerboard", "charuco", "circlegrid" (the target_type values of
// target.yaml) or "point set".
const char* BoardTypeName(BoardType type);

// Number of codes of the tag36h11 family (ids 0..586), the family of every
// rigcal/Kalibr AprilGrid.
constexpr int kNumTag36h11Codes = 587;

struct AprilGridParams {
  int tag_rows = 6;          // tags along a column (Kalibr tagRows), >= 2
  int tag_cols = 6;          // tags along a row (Kalibr tagCols), >= 2
  double tag_size = 0.088;   // edge of a tag's black border square, metres, > 0
  double tag_spacing = 0.3;  // gap between tags as a ratio of tag_size, > 0
  int tag_id_offset = 0;     // id of tag 0 (Kalibr-extension tagIdOffset), >= 0
  // Width of the black border around each tag's code, in code bits (rigcal
  // extension tagBorderBits): 2 is Kalibr's printed AprilGrid (with black
  // squares between the tags' corners), 1 the standard AprilTag 3 layout
  // (no corner squares). Only the printed pattern differs; the corner
  // geometry is the same.
  int tag_border_bits = 2;

  // Throws InputError (empty file; field = the Kalibr key, e.g. "tagSize")
  // naming the value and the broken constraint: rows/cols < 2, size or
  // spacing not finite and positive, negative offset, or tag ids beyond
  // tag36h11's 587 codes.
  void Check() const;
  // Id of the last tag, tag_id_offset + tag_rows * tag_cols - 1.
  int LastTagId() const { return tag_id_offset + tag_rows * tag_cols - 1; }
};

// Upper bound on a checkerboard's rows and cols (guards against typos such as 8000).
constexpr int kMaxCheckerboardCorners = 1000;

struct CheckerboardParams {
  int rows = 6;  // inner corners along a column (Kalibr targetRows), 2..kMaxCheckerboardCorners
  int cols = 8;  // inner corners along a row (Kalibr targetCols), 2..kMaxCheckerboardCorners
  double row_spacing = 0.04;  // distance between corner rows, metres (rowSpacingMeters), > 0
  double col_spacing = 0.04;  // distance between corner columns, metres (colSpacingMeters), > 0

  // Throws InputError (empty file; field = the Kalibr key, e.g. "targetRows")
  // when rows/cols are outside 2..kMaxCheckerboardCorners or a spacing is not finite and positive.
  void Check() const;
};

// A ChArUco board as OpenCV 4.6 (contrib aruco) draws it: aruco::CharucoBoard::create(
// squares_x, squares_y, square_length, marker_length, dictionary).
struct CharucoParams {
  int squares_x = 5;             // squares along a row (OpenCV squaresX), 3..kMaxCheckerboardCorners
  int squares_y = 7;             // squares along a column (squaresY), 3..kMaxCheckerboardCorners
  double square_length = 0.04;   // edge of a chessboard square, metres (squareLength), > 0
  double marker_length = 0.03;   // edge of a marker's black square, metres (markerLength),
                                 // in (0, square_length)
  // OpenCV's predefined dictionary, e.g. "DICT_6X6_250" (rigcal/board/aruco_dictionary.h).
  std::string dictionary = "DICT_6X6_250";
  int marker_id_offset = 0;      // id of the first marker (rigcal extension markerIdOffset)

  // Throws InputError (empty file; field = the target.yaml key) for counts below 3,
  // non-positive lengths, a marker not smaller than its square, an unknown
  // dictionary, or more markers than the dictionary has.
  void Check() const;
  // Number of markers: the white squares, floor(squares_x * squares_y / 2).
  int NumMarkers() const { return squares_x * squares_y / 2; }
};

// A grid of dark circles on a light sheet (cv::findCirclesGrid's patterns).
struct CircleGridParams {
  int rows = 7;            // circle rows (Kalibr targetRows), 2..kMaxCheckerboardCorners
  int cols = 6;            // circles per row (targetCols), 2..kMaxCheckerboardCorners
  double spacing = 0.02;   // metres (spacingMeters): the distance between neighbouring circles of
                           // a symmetric grid; half the distance between neighbours within a row
                           // (= the row pitch) of an asymmetric one
  bool asymmetric = false; // asymmetricGrid
  // Circle diameter, metres (rigcal extension circleDiameterMeters); <= 0 means the default,
  // half the distance to the nearest neighbour. Must leave the circles apart.
  double diameter = 0.0;

  void Check() const;  // InputError (field = the target.yaml key)
  // The diameter in use (the default resolved).
  double Diameter() const;
  // Distance between the centres of nearest neighbours: s, or s * sqrt(2) (asymmetric).
  double NearestDistance() const;
};

class Board;

// Builds an AprilGrid. Throws InputError as AprilGridParams::Check(), and
// for a negative board_id (field "id").
Board MakeAprilGrid(const AprilGridParams& params, int board_id = 0);
// Builds a checkerboard. Throws InputError as CheckerboardParams::Check(),
// and for a negative board_id (field "id").
Board MakeCheckerboard(const CheckerboardParams& params, int board_id = 0);

// Builds a ChArUco board / circle grid. Throws InputError as the params' Check(), and for
// a negative board_id (field "id").
Board MakeCharucoBoard(const CharucoParams& params, int board_id = 0);
Board MakeCircleGrid(const CircleGridParams& params, int board_id = 0);

// A point-set board (BoardType::kPointSet) from corner id -> point_in_board (metres, z = 0).
// Throws InputError (empty file; field "x,y,z") for no corners, a non-finite point, or a
// point off the board plane (|z| > 1e-9 m), and for a negative board_id (field "board").
Board MakePointSetBoard(std::map<int, Eigen::Vector3d> corners, int board_id);

// One planar target. Build it with MakeAprilGrid / MakeCheckerboard / MakeCharucoBoard /
// MakeCircleGrid / MakePointSetBoard.
class Board {
 public:
  BoardType type() const { return type_; }
  bool IsAprilGrid() const { return type_ == BoardType::kAprilGrid; }
  bool IsCheckerboard() const { return type_ == BoardType::kCheckerboard; }
  bool IsCharuco() const { return type_ == BoardType::kCharuco; }
  bool IsCircleGrid() const { return type_ == BoardType::kCircleGrid; }
  bool IsPointSet() const { return type_ == BoardType::kPointSet; }
  // Board id (distinguishes boards of a TargetSet), >= 0.
  int id() const { return id_; }
  // Parameters; RIGCAL_CHECK-fails (CheckError) when the board has the other type.
  const AprilGridParams& aprilgrid() const;
  const CheckerboardParams& checkerboard() const;
  const CharucoParams& charuco() const;
  const CircleGridParams& circlegrid() const;

  // Corner id -> point_in_board (metres, z = 0), sorted by id.
  const std::map<int, Eigen::Vector3d>& corners() const { return corners_; }
  int NumCorners() const { return static_cast<int>(corners_.size()); }
  bool HasCorner(int corner_id) const { return corners_.count(corner_id) > 0; }
  // Point of a corner in the board frame; CheckError when the id is not on this board.
  const Eigen::Vector3d& CornerPoint(int corner_id) const;

  // Extent of the pattern: x and y of the last corner (checkerboard), of the
  // outer top-right corner of the last tag (AprilGrid), of the chessboard
  // (ChArUco: squares times square_length), the largest x and y of the circles'
  // outlines (circle grid: from -radius), or the largest x and y of the corners
  // (point set), metres.
  Eigen::Vector2d Size() const;

  // --- AprilGrid only (CheckError on a checkerboard) ---
  int NumTags() const;
  int FirstTagId() const;  // = tag_id_offset
  int LastTagId() const;   // = tag_id_offset + NumTags() - 1
  // True when `tag_id` (with offset) is a tag of this board; false on a checkerboard.
  bool HasTag(int tag_id) const;
  // Row and column of a tag (CheckError unless HasTag(tag_id)).
  int TagRow(int tag_id) const;
  int TagCol(int tag_id) const;
  // The four corner ids of a tag, 4*tag_id + {0,1,2,3}, counter-clockwise
  // from bottom-left (CheckError unless HasTag(tag_id)).
  std::array<int, 4> TagCornerIds(int tag_id) const;
  // Centre of the tag's black square in the board frame (CheckError unless HasTag).
  Eigen::Vector3d TagCenter(int tag_id) const;
  // Tag id of a corner id (corner_id / 4); CheckError unless HasCorner(corner_id).
  int TagIdOfCorner(int corner_id) const;

  // --- Checkerboard and circle grid only (CheckError on other boards) ---
  int Rows() const;  // inner corners (circles) along a column
  int Cols() const;  // inner corners (circles) along a row
  // row * Cols() + col (CheckError when out of range).
  int CheckerboardCornerId(int row, int col) const;

  // --- ChArUco only (CheckError otherwise) ---
  // Square (column, row) holding marker `marker_id` (with offset), row counted from the
  // bottom (rigcal's y); false when the id is not one of this board's markers.
  bool CharucoMarkerSquare(int marker_id, int* col, int* row) const;
  // The marker's four corners in the board frame, in OpenCV's order: top-left,
  // top-right, bottom-right, bottom-left of the upright board (CheckError for an id
  // that is not on the board).
  std::array<Eigen::Vector3d, 4> CharucoMarkerCorners(int marker_id) const;
  // Marker id (with offset) in square (col, row), or -1 for a black square.
  int CharucoMarkerAt(int col, int row) const;

  // One-line human description, e.g. "aprilgrid 6x6 tags, tagSize 0.088 m, ...".
  std::string Description() const;

 private:
  friend Board MakeAprilGrid(const AprilGridParams& params, int board_id);
  friend Board MakeCheckerboard(const CheckerboardParams& params, int board_id);
  friend Board MakeCharucoBoard(const CharucoParams& params, int board_id);
  friend Board MakeCircleGrid(const CircleGridParams& params, int board_id);
  friend Board MakePointSetBoard(std::map<int, Eigen::Vector3d> corners, int board_id);
  friend class TargetSet;  // WithCopy renames a copy
  Board() = default;

  BoardType type_ = BoardType::kAprilGrid;
  int id_ = 0;
  AprilGridParams aprilgrid_;
  CheckerboardParams checkerboard_;
  CharucoParams charuco_;
  CircleGridParams circlegrid_;
  std::map<int, Eigen::Vector3d> corners_;
};

// Number of orderings of a grid board that look alike in one image: 1 (unique), 2 (half
// turn) or 4 (quarter turns): checkerboards with rows + cols even (4 when square),
// symmetric circle grids (4 when square), asymmetric circle grids with an even number of
// rows. 1 for every other board (AprilGrid and ChArUco ids are printed on them).
int GridOrientationSymmetry(const Board& board);

// The boards of one calibration (Model B uses one board per camera).
class TargetSet {
 public:
  TargetSet() = default;
  // Throws InputError (empty file; field "targets[i].id", "targets[i].tagIdOffset" or
  // "targets[i].markerIdOffset") when two boards share an id, two AprilGrids' tag id
  // ranges overlap, or two ChArUco boards share marker ids (in one dictionary, or in two
  // that share codes: ArucoDictionaryFamily).
  explicit TargetSet(std::vector<Board> boards);

  const std::vector<Board>& boards() const { return boards_; }
  int NumBoards() const { return static_cast<int>(boards_.size()); }
  bool empty() const { return boards_.empty(); }
  const Board& board(int index) const;  // CheckError when out of range

  // Index into boards() of the AprilGrid that owns `tag_id`, or -1 when no board has it.
  int FindBoardIndexByTagId(int tag_id) const;
  // The AprilGrid owning `tag_id`, or nullptr.
  const Board* FindBoardByTagId(int tag_id) const;
  // The board with this board id, or nullptr.
  const Board* FindBoardById(int board_id) const;
  // This set plus a second print of board `board_id` under the new id `copy_id` (same tag
  // ids and geometry): for rigs whose cameras each face their own print of one board.
  // FindBoardByTagId still answers with the original. CheckError when board_id is unknown
  // or copy_id is taken.
  TargetSet WithCopy(int board_id, int copy_id) const;

 private:
  std::vector<Board> boards_;
};

}  // namespace rigcal
