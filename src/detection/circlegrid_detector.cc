#include "rigcal/detection/circlegrid_detector.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "homography.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

using internal::Apply;
using internal::Homography;

constexpr int kMaxBlobsPerCircle = 4;

// The permutations of circle ids under the symmetries of the square lattice (turns about
// the grid's centre and mirrors) that map the board's circles onto themselves:
// perm[k] = id of the circle where circle k lands. The circles lie on the lattice of the
// spacing s, so points are looked up by their coordinates in units of s / 2 (linear time).
std::vector<std::vector<int>> GridSymmetries(const Board& board) {
  const double half = 0.5 * board.circlegrid().spacing;
  std::vector<Eigen::Vector2d> points;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  for (const auto& [id, p] : board.corners()) {
    points.push_back(p.head<2>());
    center += p.head<2>();
  }
  center /= static_cast<double>(points.size());
  auto key = [&](const Eigen::Vector2d& q) {
    return std::make_pair(std::llround(q.x() / half), std::llround(q.y() / half));
  };
  std::map<std::pair<long long, long long>, int> index;
  for (size_t k = 0; k < points.size(); ++k) index[key(points[k])] = static_cast<int>(k);
  const double tolerance = 1e-6 * half;
  std::vector<std::vector<int>> out;
  for (int mirror = 0; mirror < 2; ++mirror) {
    for (int turn = 0; turn < 4; ++turn) {
      std::vector<int> perm(points.size(), -1);
      bool ok = true;
      for (size_t k = 0; k < points.size() && ok; ++k) {
        Eigen::Vector2d d = points[k] - center;
        if (mirror) d.x() = -d.x();
        for (int t = 0; t < turn; ++t) d = Eigen::Vector2d(-d.y(), d.x());
        const Eigen::Vector2d q = center + d;
        const auto it = index.find(key(q));
        ok = it != index.end() && (points[it->second] - q).norm() < tolerance;
        if (ok) perm[k] = it->second;
      }
      if (ok) out.push_back(perm);
    }
  }
  return out;
}

// Linear part of the least-squares affine map board -> image of a labelling.
Eigen::Matrix2d AffineOf(const std::vector<Eigen::Vector2d>& board_points,
                         const std::vector<Eigen::Vector2d>& pixels) {
  const int n = static_cast<int>(pixels.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::MatrixXd b(n, 2);
  for (int i = 0; i < n; ++i) {
    A.row(i) << board_points[i].x(), board_points[i].y(), 1.0;
    b.row(i) = pixels[i].transpose();
  }
  const Eigen::MatrixXd x = A.colPivHouseholderQr().solve(b);  // 3x2
  return x.topRows<2>().transpose();
}

// Re-labels OpenCV's ordered centres so that the board is seen from its front (board y
// up is image up-ish: the affine map has a negative determinant in image coordinates).
// Among several front-facing labellings, takes the one whose x axis points most to the
// right and sets *ambiguous.
bool LabelGrid(const Board& board, const std::vector<std::vector<int>>& symmetries,
               const std::vector<cv::Point2f>& centers, std::vector<Eigen::Vector2d>* labelled,
               bool* ambiguous) {
  std::vector<Eigen::Vector2d> board_points;
  for (const auto& [id, p] : board.corners()) board_points.push_back(p.head<2>());
  int chosen_count = 0;
  double best_x = -2.0;
  for (const std::vector<int>& perm : symmetries) {
    std::vector<Eigen::Vector2d> pixels(centers.size());
    for (size_t k = 0; k < centers.size(); ++k) {
      pixels[perm[k]] = Eigen::Vector2d(centers[k].x, centers[k].y);
    }
    const Eigen::Matrix2d M = AffineOf(board_points, pixels);
    if (!(M.determinant() < 0.0)) continue;
    ++chosen_count;
    const double x_right = M.col(0).normalized().x();
    if (x_right > best_x) {
      best_x = x_right;
      *labelled = pixels;
    }
  }
  *ambiguous = chosen_count > 1;
  return chosen_count > 0;
}

// The board-to-image map near one circle: a cubic polynomial in board coordinates relative
// to the circle's centre (in units of the grid spacing), fitted to the 5x5 nearest circles
// of the grid (a quadratic on the 3x3 nearest where the grid is smaller). Perspective and
// lens distortion both bend the map; its curvature is what moves a circle's image centroid
// off the image of its centre. A quadratic on 3x3 circles left 25% of the distortion's
// effect (-0.0024 px at 200 px from the principal point on the stereo_acircles render, a
// 1.4e-5 scale error of the grid); the cubic on 5x5 leaves under 0.001 px.
struct LocalMap {
  Eigen::Vector2d center;  // board frame, metres
  double scale = 1.0;      // metres per unit
  int degree = 3;          // 2 or 3
  Eigen::Matrix<double, 2, 10> A = Eigen::Matrix<double, 2, 10>::Zero();
  static Eigen::Matrix<double, 10, 1> Basis(const Eigen::Vector2d& q) {
    const double x = q.x(), y = q.y();
    Eigen::Matrix<double, 10, 1> b;
    b << 1.0, x, y, x * x, x * y, y * y, x * x * x, x * x * y, x * y * y, y * y * y;
    return b;
  }
  static int NumTerms(int degree) { return degree == 3 ? 10 : 6; }
  Eigen::Vector2d operator()(const Eigen::Vector2d& q) const { return A * Basis(q); }
  Eigen::Matrix2d Jacobian(const Eigen::Vector2d& q) const {
    const double x = q.x(), y = q.y();
    Eigen::Matrix2d J;
    J.col(0) = A.col(1) + 2.0 * x * A.col(3) + y * A.col(4) + 3.0 * x * x * A.col(6) +
               2.0 * x * y * A.col(7) + y * y * A.col(8);
    J.col(1) = A.col(2) + x * A.col(4) + 2.0 * y * A.col(5) + x * x * A.col(7) +
               2.0 * x * y * A.col(8) + 3.0 * y * y * A.col(9);
    return J;
  }
};

bool FitLocalMap(const Board& board, const std::vector<Eigen::Vector2d>& pixels, int row, int col,
                 LocalMap* map) {
  const CircleGridParams& p = board.circlegrid();
  const int span = std::min(p.rows, p.cols) >= 5 ? 5 : 3;
  if (std::min(p.rows, p.cols) < span) return false;
  map->degree = span == 5 ? 3 : 2;
  const int terms = LocalMap::NumTerms(map->degree);
  const int r0 = std::clamp(row - span / 2, 0, p.rows - span);
  const int c0 = std::clamp(col - span / 2, 0, p.cols - span);
  map->center = board.CornerPoint(row * p.cols + col).head<2>();
  map->scale = p.spacing;
  Eigen::MatrixXd M(span * span, terms);
  Eigen::MatrixXd y(span * span, 2);
  int k = 0;
  for (int r = r0; r < r0 + span; ++r) {
    for (int c = c0; c < c0 + span; ++c, ++k) {
      const int id = r * p.cols + c;
      const Eigen::Vector2d q = (board.CornerPoint(id).head<2>() - map->center) / map->scale;
      M.row(k) = LocalMap::Basis(q).head(terms).transpose();
      y.row(k) = pixels[id].transpose();
    }
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
  if (qr.rank() < terms) return false;
  map->A.setZero();
  map->A.leftCols(terms) = qr.solve(y).transpose();
  return map->A.allFinite();
}

// Centroid of the image of the disc of radius r (metres) about the map's centre, minus the
// image of the centre: the area-weighted mean of the map over the disc (polar quadrature).
Eigen::Vector2d CentroidOffset(const LocalMap& map, double r) {
  constexpr int kRadial = 12, kAngular = 32;
  const double rho = r / map.scale;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double weight = 0.0;
  for (int i = 0; i < kRadial; ++i) {
    const double t = rho * (i + 0.5) / kRadial;
    for (int j = 0; j < kAngular; ++j) {
      const double a = 2.0 * M_PI * (j + 0.5) / kAngular;
      const Eigen::Vector2d q(t * std::cos(a), t * std::sin(a));
      const double w = t * std::abs(map.Jacobian(q).determinant());
      sum += w * map(q);
      weight += w;
    }
  }
  return sum / weight - map(Eigen::Vector2d::Zero());
}

struct Centroid {
  bool ok = false;
  Eigen::Vector2d pixel;
  double sigma_px = 0.0;
};

// Darkness centroid of circle (c, r) (board frame) in `gray`, H = local board -> image.
Centroid DarknessCentroid(const cv::Mat& gray, const Homography& H, const Eigen::Vector2d& c,
                          double r, double gap) {
  Centroid out;
  const double inner = r + 0.35 * gap, outer = r + 0.75 * gap;
  // Image box of the outer circle.
  double u0 = 1e30, u1 = -1e30, v0 = 1e30, v1 = -1e30;
  for (int k = 0; k < 32; ++k) {
    const double a = 2.0 * M_PI * k / 32.0;
    const Eigen::Vector2d q = Apply(H, c + outer * 1.05 * Eigen::Vector2d(std::cos(a), std::sin(a)));
    u0 = std::min(u0, q.x()); u1 = std::max(u1, q.x());
    v0 = std::min(v0, q.y()); v1 = std::max(v1, q.y());
  }
  const int iu0 = static_cast<int>(std::floor(u0)), iu1 = static_cast<int>(std::ceil(u1));
  const int iv0 = static_cast<int>(std::floor(v0)), iv1 = static_cast<int>(std::ceil(v1));
  if (iu0 < 0 || iv0 < 0 || iu1 >= gray.cols || iv1 >= gray.rows) return out;
  const Homography Hi = H.inverse();
  struct Sample { double u, v, value; };
  std::vector<Sample> ring, disc;
  for (int v = iv0; v <= iv1; ++v) {
    const uint8_t* row = gray.ptr<uint8_t>(v);
    for (int u = iu0; u <= iu1; ++u) {
      const double d = (Apply(Hi, Eigen::Vector2d(u, v)) - c).norm();
      if (d <= inner) disc.push_back({double(u), double(v), double(row[u])});
      else if (d <= outer) ring.push_back({double(u), double(v), double(row[u])});
    }
  }
  if (ring.size() < 12 || disc.size() < 5) return out;
  // White level B(u, v) = a + b (u - uc) + c (v - vc) on the ring.
  const Eigen::Vector2d mid = Apply(H, c);
  Eigen::MatrixXd A(ring.size(), 3);
  Eigen::VectorXd y(ring.size());
  for (size_t i = 0; i < ring.size(); ++i) {
    A.row(i) << 1.0, ring[i].u - mid.x(), ring[i].v - mid.y();
    y[i] = ring[i].value;
  }
  const Eigen::Vector3d plane = A.colPivHouseholderQr().solve(y);
  const double noise = std::sqrt((A * plane - y).squaredNorm() / std::max<double>(1, ring.size() - 3));
  double mass = 0, su = 0, sv = 0;
  for (const Sample& s : disc) {
    const double white = plane[0] + plane[1] * (s.u - mid.x()) + plane[2] * (s.v - mid.y());
    if (!(white > 1.0)) return out;
    const double w = 1.0 - s.value / white;
    mass += w;
    su += w * s.u;
    sv += w * s.v;
  }
  // The circle's darkness must be well above the noise over the disc region.
  if (!(mass > 0.0)) return out;
  out.pixel = Eigen::Vector2d(su / mass, sv / mass);
  double spread = 0.0;
  for (const Sample& s : disc) spread += (Eigen::Vector2d(s.u, s.v) - out.pixel).squaredNorm();
  const double sigma_w = noise / plane[0];
  out.sigma_px = sigma_w * std::sqrt(0.5 * spread) / mass;
  out.ok = std::isfinite(out.sigma_px) && mass > 10.0 * sigma_w * std::sqrt(double(disc.size()));
  return out;
}

// Homography from the circles within one row and column of circle (row, col), fitted to
// `pixels` (by id).
bool LocalHomography(const Board& board, const std::vector<Eigen::Vector2d>& pixels, int row,
                     int col, Homography* H) {
  const CircleGridParams& p = board.circlegrid();
  std::vector<Eigen::Vector2d> from, to;
  for (int r = std::max(0, row - 1); r <= std::min(p.rows - 1, row + 1); ++r) {
    for (int c = std::max(0, col - 1); c <= std::min(p.cols - 1, col + 1); ++c) {
      const int id = r * p.cols + c;
      from.push_back(board.CornerPoint(id).head<2>());
      to.push_back(pixels[id]);
    }
  }
  return from.size() >= 4 && internal::FitHomography(from, to, H);
}

}  // namespace

void CircleGridDetectorOptions::Check() const {
  auto positive = [](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InputError("", std::string("circlegrid.") + field,
                       "is " + std::to_string(v) + "; expected a positive number");
    }
  };
  positive(min_sigma_px, "min_sigma_px");
  positive(unrefined_sigma_px, "unrefined_sigma_px");
  positive(max_shift_px, "max_shift_px");
}

CircleGridDetector::CircleGridDetector(const TargetSet& targets,
                                       const CircleGridDetectorOptions& options)
    : options_(options) {
  options_.Check();
  for (const Board& b : targets.boards()) {
    if (b.IsCircleGrid()) {
      boards_.push_back(b);
      symmetries_.push_back(GridSymmetries(b));
    }
  }
  RIGCAL_CHECK(!boards_.empty()) << "CircleGridDetector needs a circle grid";
}

DetectionResult CircleGridDetector::Detect(const cv::Mat& gray) const {
  RIGCAL_CHECK(gray.type() == CV_8UC1) << "CircleGridDetector needs an 8-bit grey image";
  DetectionResult result;
  cv::SimpleBlobDetector::Params blob;
  blob.minArea = 8.0f;
  blob.maxArea = static_cast<float>(0.05 * gray.total());
  blob.minDistBetweenBlobs = 3.0f;
  std::vector<cv::KeyPoint> keypoints;
  cv::SimpleBlobDetector::create(blob)->detect(gray, keypoints);
  std::vector<cv::Point2f> blobs;
  for (const cv::KeyPoint& k : keypoints) blobs.push_back(k.pt);
  for (size_t b = 0; b < boards_.size(); ++b) {
    const Board& board = boards_[b];
    const CircleGridParams& p = board.circlegrid();
    std::vector<cv::Point2f> centers;
    if (static_cast<int>(blobs.size()) < board.NumCorners()) continue;
    int flags = p.asymmetric ? cv::CALIB_CB_ASYMMETRIC_GRID : cv::CALIB_CB_SYMMETRIC_GRID;
    // OpenCV's graph search grows steeply with the blobs that are not circles (3.5 s for a
    // 6x11 grid among 570 blobs of noise, 320x240): with more than 4 blobs per circle, its
    // clustering search instead (0.15 s there).
    if (static_cast<int>(blobs.size()) > kMaxBlobsPerCircle * board.NumCorners()) {
      flags |= cv::CALIB_CB_CLUSTERING;
    }
    bool found = false;
    try {
      found = cv::findCirclesGrid(blobs, cv::Size(p.cols, p.rows), centers, flags, nullptr);
    } catch (const cv::Exception& e) {  // OpenCV asserts on some blob layouts
      result.warnings.push_back(std::string("circlegrid ") + std::to_string(board.id()) +
                                ": cv::findCirclesGrid failed: " + e.what());
    }
    if (!found) continue;
    if (static_cast<int>(centers.size()) != board.NumCorners()) continue;
    std::vector<Eigen::Vector2d> initial;
    bool ambiguous = false;
    if (!LabelGrid(board, symmetries_[b], centers, &initial, &ambiguous)) continue;
    BoardObservation obs;
    obs.board_id = board.id();
    obs.orientation_ambiguous = ambiguous;
    const double radius = 0.5 * p.Diameter(), gap = p.NearestDistance() - p.Diameter();
    // Centroids in regions placed by a homography through OpenCV's centres (its error
    // only moves the region's edge, which lies on flat white); then twice the centroids'
    // offsets, from local maps fitted to the corrected centres.
    std::vector<Centroid> centroids(initial.size());
    std::vector<Eigen::Vector2d> centres = initial;
    if (options_.refine_centers) {
      for (int id = 0; id < board.NumCorners(); ++id) {
        Homography H;
        if (!LocalHomography(board, initial, id / p.cols, id % p.cols, &H)) continue;
        centroids[id] = DarknessCentroid(gray, H, board.CornerPoint(id).head<2>(), radius, gap);
        if (centroids[id].ok) centres[id] = centroids[id].pixel;
      }
    }
    for (int pass = 0; options_.refine_centers && options_.correct_perspective && pass < 2; ++pass) {
      std::vector<Eigen::Vector2d> next = centres;
      for (int id = 0; id < board.NumCorners(); ++id) {
        LocalMap map;
        if (!centroids[id].ok || !FitLocalMap(board, centres, id / p.cols, id % p.cols, &map)) {
          continue;
        }
        next[id] = centroids[id].pixel - CentroidOffset(map, radius);
      }
      centres = next;
    }
    for (int id = 0; id < board.NumCorners(); ++id) {
      CornerObservation co;
      co.corner_id = id;
      co.point_in_board = board.CornerPoint(id);
      co.pixel = centres[id];
      co.sigma_px = options_.unrefined_sigma_px;
      if (options_.refine_centers) {
        if (!centroids[id].ok || (centres[id] - initial[id]).norm() > options_.max_shift_px) continue;
        co.sigma_px = std::max(centroids[id].sigma_px, options_.min_sigma_px);
      }
      obs.corners.push_back(co);
    }
    if (obs.NumCorners() * 2 < board.NumCorners()) continue;
    if (ambiguous) {
      result.warnings.push_back("circlegrid " + std::to_string(board.id()) +
                                " looks the same after a " +
                                (GridOrientationSymmetry(board) == 4 ? "quarter" : "half") +
                                " turn: its ids in this image are provisional");
    }
    result.boards.push_back(std::move(obs));
  }
  result.status = result.boards.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
  return result;
}

}  // namespace rigcal
