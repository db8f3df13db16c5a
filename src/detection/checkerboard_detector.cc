#include "rigcal/detection/checkerboard_detector.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "rigcal/detection/corner_refinement.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

using Grid = std::vector<Eigen::Vector2d>;  // row-major, rows x cols

// Grid re-ordered by an index map: out(r, c) = in(map(r, c)).
struct Ordering {
  bool transpose = false, flip_rows = false, flip_cols = false;
};

Grid Reorder(const Grid& in, int rows, int cols, const Ordering& o) {
  Grid out(in.size());
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      int sr = o.flip_rows ? rows - 1 - r : r;
      int sc = o.flip_cols ? cols - 1 - c : c;
      if (o.transpose) std::swap(sr, sc);  // only for square boards
      out[r * cols + c] = in[sr * cols + sc];
    }
  }
  return out;
}

// Board x axis (along a row) and y axis (along a column) in the image.
void Axes(const Grid& g, int rows, int cols, Eigen::Vector2d* ex, Eigen::Vector2d* ey) {
  ex->setZero();
  ey->setZero();
  for (int r = 0; r < rows; ++r) *ex += g[r * cols + cols - 1] - g[r * cols];
  for (int c = 0; c < cols; ++c) *ey += g[(rows - 1) * cols + c] - g[c];
}

double MeanGrey(const cv::Mat& gray, const Eigen::Vector2d& p) {
  double sum = 0;
  int n = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = static_cast<int>(std::lround(p.x())) + dx, y = static_cast<int>(std::lround(p.y())) + dy;
      if (x < 0 || y < 0 || x >= gray.cols || y >= gray.rows) continue;
      sum += gray.at<uint8_t>(y, x);
      ++n;
    }
  }
  return n ? sum / n : 128.0;
}

// Grey level of the square diagonally outside corner (r, c) of `g`, away from
// the grid (dr, dc = -1 or +1 give the direction).
double OuterSquareGrey(const cv::Mat& gray, const Grid& g, int cols, int r, int c) {
  const int dr = r == 0 ? 1 : -1, dc = c == 0 ? 1 : -1;
  const Eigen::Vector2d p = g[r * cols + c];
  const Eigen::Vector2d along_c = g[r * cols + c + dc] - p, along_r = g[(r + dr) * cols + c] - p;
  return MeanGrey(gray, p - 0.5 * along_c - 0.5 * along_r);
}

double AngleOf(const BoardObservation& obs, const Board& board) {
  std::map<int, Eigen::Vector2d> px;
  for (const auto& c : obs.corners) px[c.corner_id] = c.pixel;
  Eigen::Vector2d ex = Eigen::Vector2d::Zero();
  const int rows = board.Rows(), cols = board.Cols();
  for (int r = 0; r < rows; ++r) {
    auto a = px.find(r * cols), b = px.find(r * cols + cols - 1);
    if (a != px.end() && b != px.end()) ex += b->second - a->second;
  }
  return std::atan2(ex.y(), ex.x());
}

// Rotates an observation's ids by `quarter_turns` x 90° (x 180° for
// non-square boards: quarter_turns must then be even).
void RotateIds(const Board& board, int quarter_turns, BoardObservation* obs) {
  const int rows = board.Rows(), cols = board.Cols();
  quarter_turns = ((quarter_turns % 4) + 4) % 4;
  if (quarter_turns == 0) return;
  for (auto& c : obs->corners) {
    int r = c.corner_id / cols, col = c.corner_id % cols;
    for (int q = 0; q < quarter_turns; ++q) {
      if (rows == cols) {
        const int nr = col, nc = cols - 1 - r;  // 90°: (x, y) -> (-y, x) about the centre
        r = nr;
        col = nc;
      } else {
        r = rows - 1 - r;  // two quarter turns at once
        col = cols - 1 - col;
        ++q;
      }
    }
    c.corner_id = r * cols + col;
    c.point_in_board = board.CornerPoint(c.corner_id);
  }
  std::sort(obs->corners.begin(), obs->corners.end(),
            [](const CornerObservation& a, const CornerObservation& b) { return a.corner_id < b.corner_id; });
}

double Wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

}  // namespace

void CheckerboardDetectorOptions::Check() const {
  auto fail = [](const char* name, double value, const char* what) {
    std::ostringstream s;
    s << "is " << value << "; must be " << what;
    throw InputError("", std::string("checkerboard.") + name, s.str());
  };
  if (!(refine_extent > 0.0 && refine_extent <= 0.5)) fail("refine_extent", refine_extent, "in (0, 0.5]");
  if (!(refine_max_radius_px >= 2.0)) fail("refine_max_radius_px", refine_max_radius_px, ">= 2");
  if (!(min_sigma_px > 0.0)) fail("min_sigma_px", min_sigma_px, "> 0");
  if (!(unrefined_sigma_px > 0.0)) fail("unrefined_sigma_px", unrefined_sigma_px, "> 0");
}

bool CheckerboardOrientationAmbiguous(const Board& board) {
  return board.IsCheckerboard() && (board.Rows() + board.Cols()) % 2 == 0;
}

CheckerboardDetector::CheckerboardDetector(const TargetSet& targets,
                                           const CheckerboardDetectorOptions& options)
    : options_(options) {
  options.Check();
  for (const Board& b : targets.boards())
    if (b.IsCheckerboard()) boards_.push_back(b);
  RIGCAL_CHECK(!boards_.empty()) << "CheckerboardDetector needs at least one checkerboard";
}

DetectionResult CheckerboardDetector::Detect(const cv::Mat& gray) const {
  RIGCAL_CHECK(gray.type() == CV_8UC1) << "CheckerboardDetector needs an 8-bit grey image";
  DetectionResult result;
  for (const Board& board : boards_) {
    const int rows = board.Rows(), cols = board.Cols();
    const cv::Size pattern(cols, rows);
    std::vector<cv::Point2f> pts;
    bool found = false;
    if (options_.method != CheckerboardMethod::kSectorBased) {
      found = cv::findChessboardCorners(gray, pattern, pts,
                                        cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (found) {
        // Window about a third of the smallest square.
        double side = 1e9;
        for (int r = 0; r < rows; ++r)
          for (int c = 0; c + 1 < cols; ++c)
            side = std::min(side, static_cast<double>(cv::norm(pts[r * cols + c + 1] - pts[r * cols + c])));
        const int half = std::clamp(static_cast<int>(side / 3), 2, 11);
        cv::cornerSubPix(gray, pts, cv::Size(half, half), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
      }
    }
    if (!found && options_.method != CheckerboardMethod::kClassic) {
      found = cv::findChessboardCornersSB(gray, pattern, pts, cv::CALIB_CB_NORMALIZE_IMAGE);
      if (!found) {
        found = cv::findChessboardCornersSB(gray, pattern, pts,
                                            cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE);
      }
    }
    if (!found || static_cast<int>(pts.size()) != rows * cols) continue;
    Grid g(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) g[i] = Eigen::Vector2d(pts[i].x, pts[i].y);

    // Candidate orderings with the board's front facing the camera.
    std::vector<Grid> candidates;
    for (int t = 0; t < (rows == cols ? 2 : 1); ++t) {
      for (int fr = 0; fr < 2; ++fr) {
        for (int fc = 0; fc < 2; ++fc) {
          Grid q = Reorder(g, rows, cols, Ordering{t == 1, fr == 1, fc == 1});
          Eigen::Vector2d ex, ey;
          Axes(q, rows, cols, &ex, &ey);
          if (ex.x() * ey.y() - ex.y() * ey.x() < 0) candidates.push_back(std::move(q));
        }
      }
    }
    if (candidates.empty()) continue;
    const bool ambiguous = CheckerboardOrientationAmbiguous(board);
    size_t best = 0;
    double best_score = -1e18;
    for (size_t i = 0; i < candidates.size(); ++i) {
      double score;
      if (ambiguous) {
        Eigen::Vector2d ex, ey;
        Axes(candidates[i], rows, cols, &ex, &ey);
        score = ex.x() / std::max(ex.norm(), 1e-9);  // x axis to the right
      } else {
        // The square outside corner 0 is black, the one outside the last corner white.
        score = OuterSquareGrey(gray, candidates[i], cols, rows - 1, cols - 1) -
                OuterSquareGrey(gray, candidates[i], cols, 0, 0);
      }
      if (score > best_score) {
        best_score = score;
        best = i;
      }
    }
    const Grid& q = candidates[best];

    BoardObservation obs;
    obs.board_id = board.id();
    obs.orientation_ambiguous = ambiguous;
    CornerRefinementOptions ro;
    ro.model = CornerModel::kXJunction;
    ro.window_extent = options_.refine_extent;
    ro.radius_px = options_.refine_max_radius_px;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const int id = r * cols + c;
        CornerObservation co;
        co.corner_id = id;
        co.pixel = q[id];
        co.point_in_board = board.CornerPoint(id);
        co.sigma_px = options_.unrefined_sigma_px;
        if (options_.refine_corners) {
          const Eigen::Vector2d e1 = c + 1 < cols ? q[id + 1] - q[id] : q[id] - q[id - 1];
          const Eigen::Vector2d e2 = r + 1 < rows ? q[id + cols] - q[id] : q[id] - q[id - cols];
          const CornerRefinementResult fit = RefineCorner(gray, q[id], e1, e2, ro);
          if (fit.ok) {
            co.pixel = fit.pixel;
            co.sigma_px = std::max(fit.sigma_px, options_.min_sigma_px);
          }
        }
        obs.corners.push_back(co);
      }
    }
    if (ambiguous) {
      result.warnings.push_back(
          "checkerboard " + std::to_string(board.id()) + " (" + std::to_string(cols) + "x" +
          std::to_string(rows) + " inner corners) looks the same rotated by 180 degrees (rows + cols " +
          "even): its ids are chosen from the view and checked across cameras; a board with rows + "
          "cols odd avoids this");
    }
    result.boards.push_back(std::move(obs));
  }
  std::sort(result.boards.begin(), result.boards.end(),
            [](const BoardObservation& a, const BoardObservation& b) { return a.board_id < b.board_id; });
  result.status = result.boards.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
  return result;
}

std::vector<std::string> ResolveCheckerboardOrientations(const TargetSet& targets,
                                                         std::vector<CameraObservations>* cameras) {
  std::vector<std::string> notes;
  const int num_cams = static_cast<int>(cameras->size());
  for (const Board& board : targets.boards()) {
    if (!CheckerboardOrientationAmbiguous(board)) continue;
    const int m = board.Rows() == board.Cols() ? 4 : 2;  // symmetry order
    const double step = 2 * M_PI / m;
    // frame id -> per camera: the observation (or null).
    std::map<std::string, std::vector<BoardObservation*>> frames;
    for (int c = 0; c < num_cams; ++c) {
      for (auto& f : (*cameras)[c].frames) {
        for (auto& b : f.result.boards) {
          if (b.board_id != board.id()) continue;
          auto& v = frames[f.frame_id];
          v.resize(num_cams, nullptr);
          v[c] = &b;
        }
      }
    }
    // delta[c]: typical angle of camera c's view minus camera 0's, modulo step.
    std::vector<double> delta(num_cams, 0.0);
    std::vector<bool> has_delta(num_cams, false);
    has_delta[0] = true;
    for (int c = 1; c < num_cams; ++c) {
      std::vector<double> d;
      for (auto& [id, v] : frames)
        if (v[0] && v[c]) d.push_back(Wrap(AngleOf(*v[c], board) - AngleOf(*v[0], board)));
      if (d.empty()) continue;
      double sx = 0, sy = 0;
      for (double a : d) {
        sx += std::cos(m * a);
        sy += std::sin(m * a);
      }
      const double base = std::atan2(sy, sx) / m;
      int best_k = 0, best_count = -1;
      for (int k = 0; k < m; ++k) {
        int count = 0;
        for (double a : d) count += std::abs(Wrap(a - base - k * step)) < step / 2;
        if (count > best_count) {
          best_count = count;
          best_k = k;
        }
      }
      delta[c] = Wrap(base + best_k * step);
      has_delta[c] = true;
    }
    int flipped = 0, dropped = 0;
    for (auto& [frame_id, v] : frames) {
      // Reference: the camera whose choice was most clear-cut (x axis most to the right).
      int ref = -1;
      double ref_conf = -1;
      for (int c = 0; c < num_cams; ++c) {
        if (!v[c] || !has_delta[c]) continue;
        const double conf = std::cos(AngleOf(*v[c], board));
        if (conf > ref_conf) {
          ref_conf = conf;
          ref = c;
        }
      }
      if (ref < 0) continue;
      bool consistent = true;
      for (int c = 0; c < num_cams; ++c) {
        if (c == ref || !v[c] || !has_delta[c]) continue;
        const double expected = delta[c] - delta[ref];
        const double off = Wrap(AngleOf(*v[c], board) - AngleOf(*v[ref], board) - expected);
        const int k = static_cast<int>(std::lround(off / step));
        if (k != 0) {
          RotateIds(board, (m == 4 ? 1 : 2) * k, v[c]);
          ++flipped;
        }
        const double rest = Wrap(AngleOf(*v[c], board) - AngleOf(*v[ref], board) - expected);
        if (std::abs(rest) > step / 4) consistent = false;
      }
      if (!consistent) {
        for (int c = 0; c < num_cams; ++c)
          if (v[c]) v[c]->corners.clear();
        ++dropped;
      }
    }
    // Remove emptied observations.
    for (auto& cam : *cameras) {
      for (auto& f : cam.frames) {
        auto& bs = f.result.boards;
        bs.erase(std::remove_if(bs.begin(), bs.end(), [](const BoardObservation& b) { return b.corners.empty(); }),
                 bs.end());
        if (bs.empty() && f.result.status == DetectionStatus::kOk) f.result.status = DetectionStatus::kNoBoard;
      }
    }
    std::ostringstream s;
    s << "checkerboard " << board.id() << " is orientation-ambiguous (rows + cols even): "
      << flipped << " view(s) re-ordered to agree with the other cameras, " << dropped
      << " frame(s) dropped because the cameras could not be reconciled";
    notes.push_back(s.str());
  }
  return notes;
}

}  // namespace rigcal
