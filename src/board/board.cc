#include "rigcal/board/board.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <tuple>
#include <utility>

#include "rigcal/board/aruco_dictionary.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

// Shortest text that reads back as `value`.
std::string Str(double value) {
  std::string text;
  for (int precision = 1; precision <= 17; ++precision) {
    std::ostringstream out;
    out.precision(precision);
    out << value;
    text = out.str();
    if (std::strtod(text.c_str(), nullptr) == value) break;
  }
  return text;
}

void CheckCount(int value, const char* field, const char* what, int max_value) {
  if (value < 2 || value > max_value) {
    throw InputError("", field,
                     "is " + std::to_string(value) + "; expected an integer from 2 to " +
                         std::to_string(max_value) + " (" + what + ")");
  }
}

void CheckPositive(double value, const char* field, const char* what) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError("", field, "is " + Str(value) + "; expected a positive number (" + what + ")");
  }
}

void CheckBoardId(int board_id) {
  if (board_id < 0) {
    throw InputError("", "id", "is " + std::to_string(board_id) + "; expected a board id >= 0");
  }
}

}  // namespace

const char* BoardTypeName(BoardType type) {
  switch (type) {
    case BoardType::kAprilGrid:
      return "aprilgrid";
    case BoardType::kCheckerboard:
      return "checkerboard";
    case BoardType::kCharuco:
      return "charuco";
    case BoardType::kCircleGrid:
      return "circlegrid";
    case BoardType::kPointSet:
      return "point set";
  }
  return "unknown";
}

void AprilGridParams::Check() const {
  CheckCount(tag_rows, "tagRows", "number of tag rows", kNumTag36h11Codes);
  CheckCount(tag_cols, "tagCols", "number of tag columns", kNumTag36h11Codes);
  CheckPositive(tag_size, "tagSize", "edge of a tag's black square in metres");
  CheckPositive(tag_spacing, "tagSpacing", "gap between tags as a ratio of tagSize, e.g. 0.3");
  if (tag_border_bits != 1 && tag_border_bits != 2) {
    throw InputError("", "tagBorderBits",
                     "is " + std::to_string(tag_border_bits) +
                         "; expected 2 (Kalibr's printed AprilGrid) or 1 (standard AprilTag "
                         "border, no corner squares)");
  }
  if (tag_id_offset < 0) {
    throw InputError("", "tagIdOffset",
                     "is " + std::to_string(tag_id_offset) + "; expected a tag id >= 0");
  }
  const long long last =
      static_cast<long long>(tag_id_offset) + static_cast<long long>(tag_rows) * tag_cols - 1;
  if (last >= kNumTag36h11Codes) {
    throw InputError("", "tagRows",
                     "tagIdOffset " + std::to_string(tag_id_offset) + " + tagRows " +
                         std::to_string(tag_rows) + " x tagCols " + std::to_string(tag_cols) +
                         " needs tag ids up to " + std::to_string(last) +
                         ", but tag36h11 has only ids 0.." + std::to_string(kNumTag36h11Codes - 1));
  }
}

void CheckerboardParams::Check() const {
  CheckCount(rows, "targetRows", "inner corners along a column", kMaxCheckerboardCorners);
  CheckCount(cols, "targetCols", "inner corners along a row", kMaxCheckerboardCorners);
  CheckPositive(row_spacing, "rowSpacingMeters", "distance between corner rows in metres");
  CheckPositive(col_spacing, "colSpacingMeters", "distance between corner columns in metres");
}

void CharucoParams::Check() const {
  for (const auto& [value, field, what] :
       {std::tuple<int, const char*, const char*>{squares_x, "squaresX", "squares along a row"},
        {squares_y, "squaresY", "squares along a column"}}) {
    if (value < 3 || value > kMaxCheckerboardCorners) {
      throw InputError("", field,
                       "is " + std::to_string(value) + "; expected an integer from 3 to " +
                           std::to_string(kMaxCheckerboardCorners) + " (" + what + ")");
    }
  }
  CheckPositive(square_length, "squareLength", "edge of a chessboard square in metres");
  CheckPositive(marker_length, "markerLength", "edge of a marker's black square in metres");
  if (marker_length >= square_length) {
    throw InputError("", "markerLength",
                     "is " + Str(marker_length) + " m, not smaller than squareLength " +
                         Str(square_length) + " m; a marker sits inside a white square");
  }
  if (FindArucoDictionary(dictionary) == nullptr) {
    throw InputError("", "dictionary",
                     "is '" + dictionary + "'; expected one of " + ArucoDictionaryNames());
  }
  if (marker_id_offset < 0) {
    throw InputError("", "markerIdOffset",
                     "is " + std::to_string(marker_id_offset) + "; expected a marker id >= 0");
  }
  const long long last = static_cast<long long>(marker_id_offset) + NumMarkers() - 1;
  const int size = ArucoDictionarySize(dictionary);
  if (last >= size) {
    throw InputError("", "dictionary",
                     dictionary + " has " + std::to_string(size) + " markers, but the " +
                         std::to_string(squares_x) + "x" + std::to_string(squares_y) +
                         " board with markerIdOffset " + std::to_string(marker_id_offset) +
                         " needs ids up to " + std::to_string(last) +
                         "; choose a larger dictionary");
  }
}

double CircleGridParams::NearestDistance() const {
  return asymmetric ? spacing * std::sqrt(2.0) : spacing;
}

double CircleGridParams::Diameter() const {
  return diameter > 0.0 ? diameter : 0.5 * NearestDistance();
}

void CircleGridParams::Check() const {
  CheckCount(rows, "targetRows", "circle rows", kMaxCheckerboardCorners);
  CheckCount(cols, "targetCols", "circles per row", kMaxCheckerboardCorners);
  CheckPositive(spacing, "spacingMeters", "distance between circles in metres");
  if (!std::isfinite(diameter) || diameter >= NearestDistance()) {
    throw InputError("", "circleDiameterMeters",
                     "is " + Str(diameter) + " m; neighbouring circles are " +
                         Str(NearestDistance()) + " m apart, so a diameter must be smaller " +
                         "(or leave the key out for half that distance)");
  }
}

Board MakeAprilGrid(const AprilGridParams& params, int board_id) {
  params.Check();
  CheckBoardId(board_id);
  Board board;
  board.type_ = BoardType::kAprilGrid;
  board.id_ = board_id;
  board.aprilgrid_ = params;
  const double s = params.tag_size;
  const double pitch = s + params.tag_spacing * s;
  for (int row = 0; row < params.tag_rows; ++row) {
    for (int col = 0; col < params.tag_cols; ++col) {
      const int tag_id = params.tag_id_offset + row * params.tag_cols + col;
      const double x0 = col * pitch;
      const double y0 = row * pitch;
      board.corners_[4 * tag_id + 0] = Eigen::Vector3d(x0, y0, 0.0);
      board.corners_[4 * tag_id + 1] = Eigen::Vector3d(x0 + s, y0, 0.0);
      board.corners_[4 * tag_id + 2] = Eigen::Vector3d(x0 + s, y0 + s, 0.0);
      board.corners_[4 * tag_id + 3] = Eigen::Vector3d(x0, y0 + s, 0.0);
    }
  }
  return board;
}

Board MakeCheckerboard(const CheckerboardParams& params, int board_id) {
  params.Check();
  CheckBoardId(board_id);
  Board board;
  board.type_ = BoardType::kCheckerboard;
  board.id_ = board_id;
  board.checkerboard_ = params;
  for (int row = 0; row < params.rows; ++row) {
    for (int col = 0; col < params.cols; ++col) {
      board.corners_[row * params.cols + col] =
          Eigen::Vector3d(col * params.col_spacing, row * params.row_spacing, 0.0);
    }
  }
  return board;
}

Board MakeCharucoBoard(const CharucoParams& params, int board_id) {
  params.Check();
  CheckBoardId(board_id);
  Board board;
  board.type_ = BoardType::kCharuco;
  board.id_ = board_id;
  board.charuco_ = params;
  const double L = params.square_length;
  // OpenCV numbers the inner corners row by row from the top-left (its board frame has y
  // down); rigcal's y runs up, so row k from the top sits at y = (squares_y - 1 - k) L.
  for (int k = 0; k + 1 < params.squares_y; ++k) {
    for (int x = 0; x + 1 < params.squares_x; ++x) {
      board.corners_[k * (params.squares_x - 1) + x] =
          Eigen::Vector3d((x + 1) * L, (params.squares_y - 1 - k) * L, 0.0);
    }
  }
  return board;
}

Board MakeCircleGrid(const CircleGridParams& params, int board_id) {
  params.Check();
  CheckBoardId(board_id);
  Board board;
  board.type_ = BoardType::kCircleGrid;
  board.id_ = board_id;
  board.circlegrid_ = params;
  for (int row = 0; row < params.rows; ++row) {
    for (int col = 0; col < params.cols; ++col) {
      const double x = params.asymmetric ? (2 * col + row % 2) * params.spacing : col * params.spacing;
      board.corners_[row * params.cols + col] = Eigen::Vector3d(x, row * params.spacing, 0.0);
    }
  }
  return board;
}

const AprilGridParams& Board::aprilgrid() const {
  RIGCAL_CHECK(IsAprilGrid()) << "board " << id_ << " is a " << BoardTypeName(type_);
  return aprilgrid_;
}

const CheckerboardParams& Board::checkerboard() const {
  RIGCAL_CHECK(IsCheckerboard()) << "board " << id_ << " is a " << BoardTypeName(type_);
  return checkerboard_;
}

const CharucoParams& Board::charuco() const {
  RIGCAL_CHECK(IsCharuco()) << "board " << id_ << " is a " << BoardTypeName(type_);
  return charuco_;
}

const CircleGridParams& Board::circlegrid() const {
  RIGCAL_CHECK(IsCircleGrid()) << "board " << id_ << " is a " << BoardTypeName(type_);
  return circlegrid_;
}

int Board::CharucoMarkerAt(int col, int row) const {
  const CharucoParams& p = charuco();
  RIGCAL_CHECK(col >= 0 && col < p.squares_x && row >= 0 && row < p.squares_y)
      << "square (" << col << ", " << row << ") is outside the ChArUco board";
  // OpenCV 4.6: rows counted from the top, the top-left square black, the white squares
  // numbered row by row from the top, left to right.
  const int top = p.squares_y - 1 - row;
  if (col % 2 == top % 2) return -1;  // black square
  int index = 0;
  for (int t = 0; t < top; ++t) index += (p.squares_x + (t % 2 == 0 ? 0 : 1)) / 2;
  index += (col + (top % 2 == 0 ? 0 : 1)) / 2;
  return p.marker_id_offset + index;
}

bool Board::CharucoMarkerSquare(int marker_id, int* col, int* row) const {
  const CharucoParams& p = charuco();
  int index = marker_id - p.marker_id_offset;
  if (index < 0 || index >= p.NumMarkers()) return false;
  for (int top = 0; top < p.squares_y; ++top) {
    for (int x = top % 2 == 0 ? 1 : 0; x < p.squares_x; x += 2) {
      if (index-- == 0) {
        *col = x;
        *row = p.squares_y - 1 - top;
        return true;
      }
    }
  }
  return false;
}

std::array<Eigen::Vector3d, 4> Board::CharucoMarkerCorners(int marker_id) const {
  int col = 0, row = 0;
  RIGCAL_CHECK(CharucoMarkerSquare(marker_id, &col, &row))
      << "marker " << marker_id << " is not on board " << id_;
  const double L = charuco_.square_length, m = charuco_.marker_length;
  const double x0 = col * L + 0.5 * (L - m), y1 = row * L + 0.5 * (L + m);
  return {Eigen::Vector3d(x0, y1, 0.0), Eigen::Vector3d(x0 + m, y1, 0.0),
          Eigen::Vector3d(x0 + m, y1 - m, 0.0), Eigen::Vector3d(x0, y1 - m, 0.0)};
}

const Eigen::Vector3d& Board::CornerPoint(int corner_id) const {
  const auto it = corners_.find(corner_id);
  RIGCAL_CHECK(it != corners_.end()) << "corner " << corner_id << " is not on board " << id_;
  return it->second;
}

Board MakePointSetBoard(std::map<int, Eigen::Vector3d> corners, int board_id) {
  if (board_id < 0) {
    throw InputError("", "board", "is " + std::to_string(board_id) + "; board ids are >= 0");
  }
  if (corners.empty()) {
    throw InputError("", "x,y,z", "board " + std::to_string(board_id) + " has no corners");
  }
  for (const auto& [id, p] : corners) {
    if (!p.allFinite() || std::abs(p.z()) > 1e-9) {
      std::ostringstream what;
      what << "corner " << id << " of board " << board_id << " is at (" << p.x() << ", " << p.y()
           << ", " << p.z() << ") m; board corners lie on the board plane, z = 0";
      throw InputError("", "x,y,z", what.str());
    }
  }
  Board board;
  board.type_ = BoardType::kPointSet;
  board.id_ = board_id;
  board.corners_ = std::move(corners);
  return board;
}

Eigen::Vector2d Board::Size() const {
  if (IsPointSet()) {
    Eigen::Vector2d size = Eigen::Vector2d::Zero();
    for (const auto& [id, p] : corners_) size = size.cwiseMax(p.head<2>());
    return size;
  }
  if (IsCharuco()) {
    return Eigen::Vector2d(charuco_.squares_x, charuco_.squares_y) * charuco_.square_length;
  }
  if (IsCircleGrid()) {
    Eigen::Vector2d size = Eigen::Vector2d::Zero();
    for (const auto& [id, p] : corners_) size = size.cwiseMax(p.head<2>());
    return size + Eigen::Vector2d::Constant(0.5 * circlegrid_.Diameter());
  }
  if (IsCheckerboard()) {
    return Eigen::Vector2d((checkerboard_.cols - 1) * checkerboard_.col_spacing,
                           (checkerboard_.rows - 1) * checkerboard_.row_spacing);
  }
  const double s = aprilgrid_.tag_size;
  const double g = aprilgrid_.tag_spacing * s;
  return Eigen::Vector2d(aprilgrid_.tag_cols * s + (aprilgrid_.tag_cols - 1) * g,
                         aprilgrid_.tag_rows * s + (aprilgrid_.tag_rows - 1) * g);
}

int Board::NumTags() const { return aprilgrid().tag_rows * aprilgrid().tag_cols; }
int Board::FirstTagId() const { return aprilgrid().tag_id_offset; }
int Board::LastTagId() const { return aprilgrid().LastTagId(); }

bool Board::HasTag(int tag_id) const {
  return IsAprilGrid() && tag_id >= aprilgrid_.tag_id_offset && tag_id <= aprilgrid_.LastTagId();
}

int Board::TagRow(int tag_id) const {
  RIGCAL_CHECK(HasTag(tag_id)) << "tag " << tag_id << " is not on board " << id_;
  return (tag_id - aprilgrid_.tag_id_offset) / aprilgrid_.tag_cols;
}

int Board::TagCol(int tag_id) const {
  RIGCAL_CHECK(HasTag(tag_id)) << "tag " << tag_id << " is not on board " << id_;
  return (tag_id - aprilgrid_.tag_id_offset) % aprilgrid_.tag_cols;
}

std::array<int, 4> Board::TagCornerIds(int tag_id) const {
  RIGCAL_CHECK(HasTag(tag_id)) << "tag " << tag_id << " is not on board " << id_;
  return {4 * tag_id, 4 * tag_id + 1, 4 * tag_id + 2, 4 * tag_id + 3};
}

Eigen::Vector3d Board::TagCenter(int tag_id) const {
  RIGCAL_CHECK(HasTag(tag_id)) << "tag " << tag_id << " is not on board " << id_;
  const double half = 0.5 * aprilgrid_.tag_size;
  return CornerPoint(4 * tag_id) + Eigen::Vector3d(half, half, 0.0);
}

int Board::TagIdOfCorner(int corner_id) const {
  RIGCAL_CHECK(IsAprilGrid() && HasCorner(corner_id))
      << "corner " << corner_id << " is not an AprilGrid corner of board " << id_;
  return corner_id / 4;
}

int Board::Rows() const { return IsCircleGrid() ? circlegrid_.rows : checkerboard().rows; }
int Board::Cols() const { return IsCircleGrid() ? circlegrid_.cols : checkerboard().cols; }

int Board::CheckerboardCornerId(int row, int col) const {
  RIGCAL_CHECK(row >= 0 && row < Rows() && col >= 0 && col < Cols())
      << "corner (" << row << ", " << col << ") outside the " << Rows() << "x" << Cols()
      << " grid";
  return row * Cols() + col;
}

std::string Board::Description() const {
  std::ostringstream out;
  out << "board " << id_ << ": ";
  if (IsAprilGrid()) {
    out << "aprilgrid " << aprilgrid_.tag_rows << "x" << aprilgrid_.tag_cols
        << " tags (tagRows x tagCols), tagSize " << aprilgrid_.tag_size << " m, tagSpacing "
        << aprilgrid_.tag_spacing << ", tag ids " << FirstTagId() << ".." << LastTagId()
        << (aprilgrid_.tag_border_bits == 1 ? ", 1-bit tag border" : "");
  } else if (IsCharuco()) {
    out << "charuco " << charuco_.squares_x << "x" << charuco_.squares_y
        << " squares (squaresX x squaresY), squareLength " << charuco_.square_length
        << " m, markerLength " << charuco_.marker_length << " m, " << charuco_.dictionary
        << ", marker ids " << charuco_.marker_id_offset << ".."
        << charuco_.marker_id_offset + charuco_.NumMarkers() - 1;
  } else if (IsCircleGrid()) {
    out << (circlegrid_.asymmetric ? "asymmetric" : "symmetric") << " circlegrid "
        << circlegrid_.rows << "x" << circlegrid_.cols
        << " circles (targetRows x targetCols), spacing " << circlegrid_.spacing
        << " m, diameter " << circlegrid_.Diameter() << " m";
  } else if (IsPointSet()) {
    const Eigen::Vector2d size = Size();
    out << "point set of " << NumCorners() << " corners (board coordinates from the observation "
        << "files), extent " << size.x() << " x " << size.y() << " m";
  } else {
    out << "checkerboard " << checkerboard_.rows << "x" << checkerboard_.cols
        << " inner corners (targetRows x targetCols), spacing " << checkerboard_.row_spacing
        << " x " << checkerboard_.col_spacing << " m";
  }
  return out.str();
}

int GridOrientationSymmetry(const Board& board) {
  if (board.IsCheckerboard()) {
    if ((board.Rows() + board.Cols()) % 2 != 0) return 1;
    return board.Rows() == board.Cols() ? 4 : 2;
  }
  if (board.IsCircleGrid()) {
    const CircleGridParams& p = board.circlegrid();
    if (p.asymmetric) return p.rows % 2 == 0 ? 2 : 1;
    return p.rows == p.cols ? 4 : 2;
  }
  return 1;
}

TargetSet::TargetSet(std::vector<Board> boards) : boards_(std::move(boards)) {
  const auto field = [](size_t i, const char* key) {
    return "targets[" + std::to_string(i) + "]." + key;
  };
  for (size_t i = 0; i < boards_.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (boards_[i].id() == boards_[j].id()) {
        throw InputError("", field(i, "id"),
                         "board id " + std::to_string(boards_[i].id()) +
                             " is already used by targets[" + std::to_string(j) +
                             "]; give every board a different id");
      }
      if (boards_[i].IsCharuco() && boards_[j].IsCharuco() &&
          ArucoDictionaryFamily(boards_[i].charuco().dictionary) ==
              ArucoDictionaryFamily(boards_[j].charuco().dictionary)) {
        const CharucoParams& a = boards_[i].charuco();
        const CharucoParams& b = boards_[j].charuco();
        if (a.marker_id_offset < b.marker_id_offset + b.NumMarkers() &&
            b.marker_id_offset < a.marker_id_offset + a.NumMarkers()) {
          throw InputError("", field(i, "markerIdOffset"),
                           "marker ids " + std::to_string(a.marker_id_offset) + ".." +
                               std::to_string(a.marker_id_offset + a.NumMarkers() - 1) +
                               " overlap those of targets[" + std::to_string(j) +
                               "] (" + b.dictionary + " shares " + a.dictionary + "'s codes)" +
                               "; choose markerIdOffset so that the ranges are disjoint");
        }
      }
      if (boards_[i].IsAprilGrid() && boards_[j].IsAprilGrid() &&
          boards_[i].FirstTagId() <= boards_[j].LastTagId() &&
          boards_[j].FirstTagId() <= boards_[i].LastTagId()) {
        throw InputError(
            "", field(i, "tagIdOffset"),
            "tag ids " + std::to_string(boards_[i].FirstTagId()) + ".." +
                std::to_string(boards_[i].LastTagId()) + " overlap tag ids " +
                std::to_string(boards_[j].FirstTagId()) + ".." +
                std::to_string(boards_[j].LastTagId()) + " of targets[" + std::to_string(j) +
                "]; choose tagIdOffset so that the boards' tag id ranges are disjoint");
      }
    }
  }
}

TargetSet TargetSet::WithCopy(int board_id, int copy_id) const {
  const Board* original = FindBoardById(board_id);
  RIGCAL_CHECK(original != nullptr) << "no board " << board_id;
  RIGCAL_CHECK(FindBoardById(copy_id) == nullptr) << "board id " << copy_id << " is taken";
  TargetSet out = *this;  // already validated; the copy shares its tag ids on purpose
  Board copy = *original;
  copy.id_ = copy_id;
  out.boards_.push_back(copy);
  return out;
}

const Board& TargetSet::board(int index) const {
  RIGCAL_CHECK(index >= 0 && index < NumBoards())
      << "board index " << index << " out of range (" << NumBoards() << " boards)";
  return boards_[static_cast<size_t>(index)];
}

int TargetSet::FindBoardIndexByTagId(int tag_id) const {
  for (size_t i = 0; i < boards_.size(); ++i) {
    if (boards_[i].HasTag(tag_id)) return static_cast<int>(i);
  }
  return -1;
}

const Board* TargetSet::FindBoardByTagId(int tag_id) const {
  const int index = FindBoardIndexByTagId(tag_id);
  return index < 0 ? nullptr : &boards_[static_cast<size_t>(index)];
}

const Board* TargetSet::FindBoardById(int board_id) const {
  for (const Board& board : boards_) {
    if (board.id() == board_id) return &board;
  }
  return nullptr;
}

}  // namespace rigcal
