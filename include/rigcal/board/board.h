// Planar calibration targets: AprilGrids and checkerboards, their corner ids
// and the corners' 3D coordinates in the board frame.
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
enum class BoardType { kAprilGrid, kCheckerboard, kPointSet };

// "aprilgrid", "checkerboard" (the target_type values of target.yaml) or "point set".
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

class Board;

// Builds an AprilGrid. Throws InputError as AprilGridParams::Check(), and
// for a negative board_id (field "id").
Board MakeAprilGrid(const AprilGridParams& params, int board_id = 0);
// Builds a checkerboard. Throws InputError as CheckerboardParams::Check(),
// and for a negative board_id (field "id").
Board MakeCheckerboard(const CheckerboardParams& params, int board_id = 0);

// A point-set board (BoardType::kPointSet) from corner id -> point_in_board (metres, z = 0).
// Throws InputError (empty file; field "x,y,z") for no corners, a non-finite point, or a
// point off the board plane (|z| > 1e-9 m), and for a negative board_id (field "board").
Board MakePointSetBoard(std::map<int, Eigen::Vector3d> corners, int board_id);

// One planar target. Build it with MakeAprilGrid / MakeCheckerboard / MakePointSetBoard.
class Board {
 public:
  BoardType type() const { return type_; }
  bool IsAprilGrid() const { return type_ == BoardType::kAprilGrid; }
  bool IsCheckerboard() const { return type_ == BoardType::kCheckerboard; }
  bool IsPointSet() const { return type_ == BoardType::kPointSet; }
  // Board id (distinguishes boards of a TargetSet), >= 0.
  int id() const { return id_; }
  // Parameters; RIGCAL_CHECK-fails (CheckError) when the board has the other type.
  const AprilGridParams& aprilgrid() const;
  const CheckerboardParams& checkerboard() const;

  // Corner id -> point_in_board (metres, z = 0), sorted by id.
  const std::map<int, Eigen::Vector3d>& corners() const { return corners_; }
  int NumCorners() const { return static_cast<int>(corners_.size()); }
  bool HasCorner(int corner_id) const { return corners_.count(corner_id) > 0; }
  // Point of a corner in the board frame; CheckError when the id is not on this board.
  const Eigen::Vector3d& CornerPoint(int corner_id) const;

  // Extent of the pattern: x and y of the last corner (checkerboard), of the
  // outer top-right corner of the last tag (AprilGrid), or the largest x and y
  // of the corners (point set), metres.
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

  // --- Checkerboard only (CheckError on an AprilGrid) ---
  int Rows() const;  // inner corners along a column
  int Cols() const;  // inner corners along a row
  // row * Cols() + col (CheckError when out of range).
  int CheckerboardCornerId(int row, int col) const;

  // One-line human description, e.g. "aprilgrid 6x6 tags, tagSize 0.088 m, ...".
  std::string Description() const;

 private:
  friend Board MakeAprilGrid(const AprilGridParams& params, int board_id);
  friend Board MakeCheckerboard(const CheckerboardParams& params, int board_id);
  friend Board MakePointSetBoard(std::map<int, Eigen::Vector3d> corners, int board_id);
  friend class TargetSet;  // WithCopy renames a copy
  Board() = default;

  BoardType type_ = BoardType::kAprilGrid;
  int id_ = 0;
  AprilGridParams aprilgrid_;
  CheckerboardParams checkerboard_;
  std::map<int, Eigen::Vector3d> corners_;
};

// The boards of one calibration (Model B uses one board per camera).
class TargetSet {
 public:
  TargetSet() = default;
  // Throws InputError (empty file; field "targets[i].id" or
  // "targets[i].tagIdOffset") when two boards share an id or two AprilGrids'
  // tag id ranges overlap.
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
