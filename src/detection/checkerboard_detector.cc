#include "rigcal/detection/checkerboard_detector.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "rigcal/detection/corner_refinement.h"
#include "rigcal/data/dataset.h"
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

// cv::cornerSubPix on `pts` with a window about a third of the grid's
// smallest square (measured on `grid`, the full rows x cols grid; `pts`
// itself when null).
void CornerSubPix(const cv::Mat& gray, int rows, int cols, std::vector<cv::Point2f>* pts,
                  const Grid* grid = nullptr) {
  double side = 1e9;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const int i = r * cols + c;
      side = std::min(side, grid ? ((*grid)[i + 1] - (*grid)[i]).norm()
                                 : static_cast<double>(cv::norm((*pts)[i + 1] - (*pts)[i])));
    }
  }
  const int half = std::clamp(static_cast<int>(side / 3), 2, 11);
  cv::cornerSubPix(gray, *pts, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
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
  return GridOrientationSymmetry(board) > 1;
}

CheckerboardDetector::CheckerboardDetector(const TargetSet& targets,
                                           const CheckerboardDetectorOptions& options)
    : options_(options) {
  options.Check();
  for (const Board& b : targets.boards())
    if (b.IsCheckerboard()) boards_.push_back(b);
  RIGCAL_CHECK(!boards_.empty()) << "CheckerboardDetector needs at least one checkerboard";
}

namespace {

// The board's inner corners by OpenCV's detectors (the classic one first unless the options
// say otherwise, then the sector-based one, then exhaustive), in OpenCV's order; false when
// no complete grid was found. *sector_based tells which detector found it.
bool FindCornerGrid(const cv::Mat& gray, const Board& board,
                    const CheckerboardDetectorOptions& options, Grid* grid, bool* sector_based) {
  const int rows = board.Rows(), cols = board.Cols();
  const cv::Size pattern(cols, rows);
  std::vector<cv::Point2f> pts;
  bool found = false;
  if (options.method != CheckerboardMethod::kSectorBased) {
    found = cv::findChessboardCorners(gray, pattern, pts,
                                      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    // cornerSubPix here only without rigcal's fit, which starts from the
    // classic detector's corners as they come (cornerSubPix first cost
    // more than the fit itself) and falls back to cornerSubPix below for
    // the corners whose fit fails.
    if (found && !options.refine_corners) CornerSubPix(gray, rows, cols, &pts);
  }
  *sector_based = false;
  if (!found && options.method != CheckerboardMethod::kClassic) {
    *sector_based = true;
    found = cv::findChessboardCornersSB(gray, pattern, pts, cv::CALIB_CB_NORMALIZE_IMAGE);
    if (!found) {
      found = cv::findChessboardCornersSB(gray, pattern, pts,
                                          cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE);
    }
  }
  if (!found || static_cast<int>(pts.size()) != rows * cols) return false;
  grid->resize(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) (*grid)[i] = Eigen::Vector2d(pts[i].x, pts[i].y);
  return true;
}

// The grid re-ordered to the board's ids: of the orderings with the board's front facing the
// camera, the one whose corner 0 has the black outer square (for an orientation-ambiguous
// board: whose x axis points most to the right). False when no ordering faces the camera.
bool OrderCornerGrid(const cv::Mat& gray, const Board& board, const Grid& g, Grid* ordered) {
  const int rows = board.Rows(), cols = board.Cols();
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
  if (candidates.empty()) return false;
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
  *ordered = std::move(candidates[best]);
  return true;
}

// The observation of `board` from its ordered grid `q`: each corner refined by rigcal's
// X-junction fit (when the options ask for it), and, for the classic detector's corners,
// cornerSubPix where the fit failed.
BoardObservation RefinedObservation(const cv::Mat& gray, const Board& board,
                                    const CheckerboardDetectorOptions& options, const Grid& q,
                                    bool sector_based) {
  const int rows = board.Rows(), cols = board.Cols();
  BoardObservation obs;
  obs.board_id = board.id();
  obs.orientation_ambiguous = CheckerboardOrientationAmbiguous(board);
  CornerRefinementOptions ro;
  ro.model = CornerModel::kXJunction;
  ro.window_extent = options.refine_extent;
  ro.radius_px = options.refine_max_radius_px;
  std::vector<int> unrefined;  // corners whose fit failed
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int id = r * cols + c;
      CornerObservation co;
      co.corner_id = id;
      co.pixel = q[id];
      co.point_in_board = board.CornerPoint(id);
      co.sigma_px = options.unrefined_sigma_px;
      if (options.refine_corners) {
        const Eigen::Vector2d e1 = c + 1 < cols ? q[id + 1] - q[id] : q[id] - q[id - 1];
        const Eigen::Vector2d e2 = r + 1 < rows ? q[id + cols] - q[id] : q[id] - q[id - cols];
        const CornerRefinementResult fit = RefineCorner(gray, q[id], e1, e2, ro);
        if (fit.ok) {
          co.pixel = fit.pixel;
          co.sigma_px = std::max(fit.sigma_px, options.min_sigma_px);
        } else {
          unrefined.push_back(id);
        }
      }
      obs.corners.push_back(co);
    }
  }
  if (!unrefined.empty() && !sector_based) {
    // The classic detector's corners are no sub-pixel estimates: cornerSubPix
    // for those the fit could not refine.
    std::vector<cv::Point2f> fallback;
    for (int id : unrefined) {
      fallback.emplace_back(static_cast<float>(q[id].x()), static_cast<float>(q[id].y()));
    }
    CornerSubPix(gray, rows, cols, &fallback, &q);
    for (size_t i = 0; i < unrefined.size(); ++i) {
      obs.corners[unrefined[i]].pixel = Eigen::Vector2d(fallback[i].x, fallback[i].y);
    }
  }
  return obs;
}

}  // namespace

DetectionResult CheckerboardDetector::Detect(const cv::Mat& gray) const {
  RIGCAL_CHECK(gray.type() == CV_8UC1) << "CheckerboardDetector needs an 8-bit grey image";
  DetectionResult result;
  for (const Board& board : boards_) {
    Grid grid, ordered;
    bool sector_based = false;
    if (!FindCornerGrid(gray, board, options_, &grid, &sector_based)) continue;
    if (!OrderCornerGrid(gray, board, grid, &ordered)) continue;
    BoardObservation obs = RefinedObservation(gray, board, options_, ordered, sector_based);
    if (obs.orientation_ambiguous) {
      result.warnings.push_back(
          "checkerboard " + std::to_string(board.id()) + " (" + std::to_string(board.Cols()) +
          "x" + std::to_string(board.Rows()) +
          " inner corners) looks the same rotated by 180 degrees (rows + cols even): its ids "
          "are chosen from the view and checked across cameras; a board with rows + cols odd "
          "avoids this");
    }
    result.boards.push_back(std::move(obs));
  }
  std::sort(result.boards.begin(), result.boards.end(),
            [](const BoardObservation& a, const BoardObservation& b) { return a.board_id < b.board_id; });
  result.status = result.boards.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
  return result;
}

namespace {

// Union-find over observations with, per observation, its label offset to
// its root modulo m: label(x) = label(root) + offset(x) (mod m).
class LabelForest {
 public:
  LabelForest(int n, int m) : parent_(n), offset_(n, 0), m_(m) {
    for (int i = 0; i < n; ++i) parent_[i] = i;
  }
  int Find(int x, int* offset) {
    int off = 0, r = x;
    while (parent_[r] != r) {
      off += offset_[r];
      r = parent_[r];
    }
    // Path compression.
    int cur = x, cur_off = off;
    while (parent_[cur] != cur) {
      const int next = parent_[cur], next_off = cur_off - offset_[cur];
      parent_[cur] = r;
      offset_[cur] = Mod(cur_off);
      cur = next;
      cur_off = next_off;
    }
    *offset = Mod(off);
    return r;
  }
  // Adds label(y) - label(x) = d; false (and nothing changed) when that
  // contradicts what is known.
  bool Join(int x, int y, int d) {
    int ox, oy;
    const int rx = Find(x, &ox), ry = Find(y, &oy);
    if (rx == ry) return Mod(oy - ox - d) == 0;
    // label(ry) = label(rx) + ox + d - oy.
    parent_[ry] = rx;
    offset_[ry] = Mod(ox + d - oy);
    return true;
  }

 private:
  int Mod(int v) const { return ((v % m_) + m_) % m_; }
  std::vector<int> parent_, offset_;
  int m_;
};

// One camera's observation of an ambiguous board: a node of the label graph.
struct OrientationNode {
  int cam;
  std::string frame_id;
  BoardObservation* obs;
  double angle;  // AngleOf
};

// The observations of one ambiguous board, per camera in frame order and per frame.
struct OrientationGraph {
  std::vector<OrientationNode> nodes;
  std::vector<std::vector<int>> by_cam;              // node indices in frame order
  std::map<std::string, std::vector<int>> by_frame;  // frame id -> node per camera (-1: none)
};

OrientationGraph CollectOrientationNodes(const Board& board,
                                         std::vector<CameraObservations>* cameras) {
  const int num_cams = static_cast<int>(cameras->size());
  OrientationGraph g;
  g.by_cam.resize(num_cams);
  for (int c = 0; c < num_cams; ++c) {
    std::vector<FrameObservations*> frames;
    for (auto& f : (*cameras)[c].frames) frames.push_back(&f);
    std::stable_sort(frames.begin(), frames.end(),
                     [](const FrameObservations* a, const FrameObservations* b) {
                       return NaturalLess(a->frame_id, b->frame_id);
                     });
    for (FrameObservations* f : frames) {
      for (auto& b : f->result.boards) {
        if (b.board_id != board.id() || b.corners.empty()) continue;
        const int i = static_cast<int>(g.nodes.size());
        g.nodes.push_back({c, f->frame_id, &b, AngleOf(b, board)});
        g.by_cam[c].push_back(i);
        auto& v = g.by_frame[f->frame_id];
        v.resize(num_cams, -1);
        v[c] = i;
      }
    }
  }
  return g;
}

// Typical angle of camera c2's view minus camera c1's, modulo the step (circular mean of m
// times the differences), per camera pair that sees the board in some frame.
std::map<std::pair<int, int>, double> TypicalAngleDifferences(const OrientationGraph& g,
                                                              int num_cams, int m) {
  std::map<std::pair<int, int>, double> delta;
  for (int c1 = 0; c1 < num_cams; ++c1) {
    for (int c2 = c1 + 1; c2 < num_cams; ++c2) {
      double sx = 0, sy = 0;
      int n = 0;
      for (auto& [id, v] : g.by_frame) {
        if (v[c1] < 0 || v[c2] < 0) continue;
        const double a = Wrap(g.nodes[v[c2]].angle - g.nodes[v[c1]].angle);
        sx += std::cos(m * a);
        sy += std::sin(m * a);
        ++n;
      }
      if (n > 0) delta[{c1, c2}] = std::atan2(sy, sx) / m;
    }
  }
  return delta;
}

// Evidence: label(y) - label(x) = d with its residual.
struct OrientationLink {
  int x, y, d;
  double residual;
  bool across;  // across cameras (else over time)
};

// The clear-cut links (residual below a quarter step), across cameras first, each kind from
// the most clear-cut on.
std::vector<OrientationLink> OrientationLinks(const OrientationGraph& g, int num_cams,
                                              double step,
                                              const std::map<std::pair<int, int>, double>& delta) {
  std::vector<OrientationLink> links;
  auto add_link = [&](int x, int y, double expected, bool across) {
    // After labelling, angle(y) + d_y step - angle(x) - d_x step = expected.
    const double off = Wrap(expected - (g.nodes[y].angle - g.nodes[x].angle));
    const int d = static_cast<int>(std::lround(off / step));
    const double residual = std::abs(Wrap(off - d * step));
    if (residual < step / 4) links.push_back({x, y, d, residual, across});
  };
  for (int c = 0; c < num_cams; ++c) {
    for (size_t i = 1; i < g.by_cam[c].size(); ++i) {
      add_link(g.by_cam[c][i - 1], g.by_cam[c][i], 0.0, false);
    }
  }
  for (auto& [id, v] : g.by_frame) {
    for (int c1 = 0; c1 < num_cams; ++c1) {
      for (int c2 = c1 + 1; c2 < num_cams; ++c2) {
        if (v[c1] < 0 || v[c2] < 0) continue;
        add_link(v[c1], v[c2], delta.at({c1, c2}), true);
      }
    }
  }
  // Across cameras first (a rig's cameras keep their angle whatever the
  // motion; a camera's neighbouring frames only if the motion is slow).
  std::stable_sort(links.begin(), links.end(), [](const OrientationLink& a, const OrientationLink& b) {
    return a.across != b.across ? a.across : a.residual < b.residual;
  });
  return links;
}

// Applies the links that do not contradict those before (the count of those that do goes to
// *contradicted), then turns every group of linked observations by the common turn that puts
// its x axes most to the right. The group root of each node goes to *root; returns the
// number of observations re-ordered.
int LabelAndTurn(const Board& board, int m, double step, const std::vector<OrientationLink>& links,
                 OrientationGraph* g, std::vector<int>* root, int* contradicted) {
  const int turns_per_step = m == 4 ? 1 : 2;  // RotateIds quarter turns per step
  std::vector<OrientationNode>& nodes = g->nodes;
  LabelForest forest(static_cast<int>(nodes.size()), m);
  *contradicted = 0;
  for (const OrientationLink& l : links) *contradicted += !forest.Join(l.x, l.y, l.d);
  std::map<int, std::vector<double>> score;  // root -> per turn k: sum of cos(angle)
  std::vector<int> label(nodes.size());
  root->assign(nodes.size(), 0);
  for (size_t i = 0; i < nodes.size(); ++i) {
    (*root)[i] = forest.Find(static_cast<int>(i), &label[i]);
    auto& sc = score[(*root)[i]];
    sc.resize(m, 0.0);
    for (int k = 0; k < m; ++k) sc[k] += std::cos(nodes[i].angle + (label[i] + k) * step);
  }
  int reordered = 0;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const auto& sc = score[(*root)[i]];
    const int k0 = static_cast<int>(std::max_element(sc.begin(), sc.end()) - sc.begin());
    const int k = (label[i] + k0) % m;
    if (k != 0) {
      RotateIds(board, turns_per_step * k, nodes[i].obs);
      nodes[i].angle = AngleOf(*nodes[i].obs, board);
      ++reordered;
    }
  }
  return reordered;
}

// Clears this board's corners in every camera of the frames whose cameras still disagree;
// returns how many frames.
int DropInconsistentFrames(const std::map<std::pair<int, int>, double>& delta, int num_cams,
                           double step, OrientationGraph* g) {
  int dropped = 0;
  for (auto& [id, v] : g->by_frame) {
    bool consistent = true;
    for (int c1 = 0; c1 < num_cams; ++c1) {
      for (int c2 = c1 + 1; c2 < num_cams; ++c2) {
        if (v[c1] < 0 || v[c2] < 0) continue;
        const double rest =
            Wrap(g->nodes[v[c2]].angle - g->nodes[v[c1]].angle - delta.at({c1, c2}));
        if (std::abs(rest) > step / 4) consistent = false;
      }
    }
    if (consistent) continue;
    for (int c = 0; c < num_cams; ++c) {
      if (v[c] >= 0) g->nodes[v[c]].obs->corners.clear();
    }
    ++dropped;
  }
  return dropped;
}

// Removes the observations emptied above (a frame left without boards is kNoBoard).
void RemoveEmptiedObservations(std::vector<CameraObservations>* cameras) {
  for (auto& cam : *cameras) {
    for (auto& f : cam.frames) {
      auto& bs = f.result.boards;
      bs.erase(std::remove_if(bs.begin(), bs.end(),
                              [](const BoardObservation& b) { return b.corners.empty(); }),
               bs.end());
      if (bs.empty() && f.result.status == DetectionStatus::kOk) {
        f.result.status = DetectionStatus::kNoBoard;
      }
    }
  }
}

}  // namespace

// Every observation of an ambiguous board gets a label k (it is re-ordered by
// k turns of the board's symmetry, which adds k * step to its in-image angle
// AngleOf). Two kinds of evidence relate labels:
//  - over time, within a camera: the board's in-image angle changes little
//    between a camera's consecutive observations, so the labels are chosen
//    to keep it continuous (a camera whose single-image choice flips as the
//    board turns past 90 degrees is followed through the flip);
//  - across cameras, within a frame: the in-image angle between two
//    cameras' views of the board is nearly constant over a rigid rig's
//    frames (its typical value per camera pair from all frames both see).
// Each piece of evidence fixes a label difference when its angle residual
// is below a quarter step (clear-cut); they are applied across cameras
// first, each kind from the most clear-cut on, each only if it does not
// contradict those before. Every
// group of linked observations then takes the common turn that puts its x
// axes most to the right in the images. Frames whose cameras still disagree
// have that board's observations removed from every camera.
std::vector<std::string> ResolveCheckerboardOrientations(const TargetSet& targets,
                                                         std::vector<CameraObservations>* cameras) {
  std::vector<std::string> notes;
  const int num_cams = static_cast<int>(cameras->size());
  for (const Board& board : targets.boards()) {
    if (!CheckerboardOrientationAmbiguous(board)) continue;
    const int m = GridOrientationSymmetry(board);  // symmetry order
    const double step = 2 * M_PI / m;
    OrientationGraph g = CollectOrientationNodes(board, cameras);
    if (g.nodes.empty()) continue;
    const std::map<std::pair<int, int>, double> delta = TypicalAngleDifferences(g, num_cams, m);
    const std::vector<OrientationLink> links = OrientationLinks(g, num_cams, step, delta);
    std::vector<int> root;
    int contradicted = 0;
    const int reordered = LabelAndTurn(board, m, step, links, &g, &root, &contradicted);
    // Groups per camera: more than one means a camera's orientation could not
    // be followed across some gap (too large a turn between observations).
    int breaks = 0;
    for (int c = 0; c < num_cams; ++c) {
      for (size_t i = 1; i < g.by_cam[c].size(); ++i) {
        breaks += root[g.by_cam[c][i]] != root[g.by_cam[c][i - 1]];
      }
    }
    const int dropped = DropInconsistentFrames(delta, num_cams, step, &g);
    RemoveEmptiedObservations(cameras);
    std::ostringstream s;
    s << BoardTypeName(board.type()) << " " << board.id() << " is orientation-ambiguous ("
      << (board.IsCheckerboard() ? "rows + cols even" : "symmetric grid") << "): " << reordered
      << " view(s) re-ordered to agree with the camera's neighbouring frames and with the other cameras, "
      << dropped << " frame(s) dropped because the cameras could not be reconciled";
    if (breaks > 0) {
      s << "; in " << breaks << " place(s) a camera's views could not be linked to its previous view "
        << "(the board turned too far in between), so the ids on either side may differ by a "
        << (m == 4 ? "quarter or half" : "half") << " turn";
    }
    if (contradicted > 0) s << "; " << contradicted << " weaker cue(s) disagreed and were ignored";
    notes.push_back(s.str());
  }
  return notes;
}

}  // namespace rigcal
