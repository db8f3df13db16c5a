#include "feature_tracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "rigcal/util/error.h"

namespace rigcal::vo {
namespace {

// Minimum eigenvalue of the 5x5 mean structure tensor of the Sobel gradients
// (grey levels per pixel), CV_32F.
cv::Mat MinEigenvalue(const cv::Mat& image) {
  cv::Mat gx, gy;
  cv::Sobel(image, gx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0.0, cv::BORDER_REFLECT_101);
  cv::Sobel(image, gy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0.0, cv::BORDER_REFLECT_101);
  cv::Mat gxx = gx.mul(gx), gyy = gy.mul(gy), gxy = gx.mul(gy);
  const cv::Size block(5, 5);
  cv::boxFilter(gxx, gxx, -1, block, cv::Point(-1, -1), true, cv::BORDER_REFLECT_101);
  cv::boxFilter(gyy, gyy, -1, block, cv::Point(-1, -1), true, cv::BORDER_REFLECT_101);
  cv::boxFilter(gxy, gxy, -1, block, cv::Point(-1, -1), true, cv::BORDER_REFLECT_101);
  const cv::Mat half_diff = 0.5 * (gxx - gyy);
  cv::Mat root;
  cv::sqrt(half_diff.mul(half_diff) + gxy.mul(gxy), root);
  return cv::Mat(0.5 * (gxx + gyy) - root);
}

int Margin(const VisualOdometryOptions& options) {
  return std::max(options.klt_window_px, options.patch_window_px) / 2 + 2;
}

struct Candidate {
  float value;  // minimum eigenvalue
  int x, y;
};

// Local maxima (3x3) of the corner response at least `margin` from the
// border and above max(min_corner_eigenvalue, corner_quality * strongest),
// strongest first (ties in raster order).
std::vector<Candidate> CornerCandidates(const cv::Mat& image, int margin,
                                        const VisualOdometryOptions& options) {
  const cv::Mat eigen = MinEigenvalue(image);
  double strongest = 0.0;
  cv::minMaxLoc(eigen, nullptr, &strongest);
  const double threshold =
      std::max(options.min_corner_eigenvalue, options.corner_quality * strongest);
  cv::Mat dilated;
  cv::dilate(eigen, dilated, cv::Mat());
  std::vector<Candidate> candidates;
  for (int y = margin; y < image.rows - margin; ++y) {
    const float* e = eigen.ptr<float>(y);
    const float* d = dilated.ptr<float>(y);
    for (int x = margin; x < image.cols - margin; ++x) {
      if (e[x] >= threshold && e[x] == d[x]) candidates.push_back({e[x], x, y});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.value > b.value; });
  return candidates;
}

// Cubic convolution (Keys, a = -0.5): weights of the taps at -1, 0, 1, 2 for
// the fractional position t in [0, 1), and their derivatives d/dt.
inline void CubicWeights(float t, float w[4], float dw[4]) {
  constexpr float a = -0.5f;
  auto near = [](float s) { return ((a + 2) * s - (a + 3)) * s * s + 1; };        // |s| <= 1
  auto far = [](float s) { return ((a * s - 5 * a) * s + 8 * a) * s - 4 * a; };    // 1 < |s| < 2
  auto near_d = [](float s) { return (3 * (a + 2) * s - 2 * (a + 3)) * s; };
  auto far_d = [](float s) { return (3 * a * s - 10 * a) * s + 8 * a; };
  w[0] = far(1 + t);
  w[1] = near(t);
  w[2] = near(1 - t);
  w[3] = far(2 - t);
  dw[0] = far_d(1 + t);
  dw[1] = near_d(t);
  dw[2] = -near_d(1 - t);
  dw[3] = -far_d(2 - t);
}

// Bicubic sample of a CV_32F image and the derivatives of the interpolant;
// false where the 4x4 neighbourhood leaves the image.
inline bool SampleBicubic(const cv::Mat& image, float x, float y, float* value, float* dx,
                          float* dy) {
  if (!(x >= 1.0f && y >= 1.0f && x < image.cols - 2 && y < image.rows - 2)) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  float wx[4], dwx[4], wy[4], dwy[4];
  CubicWeights(x - x0, wx, dwx);
  CubicWeights(y - y0, wy, dwy);
  float v = 0.0f, gx = 0.0f, gy = 0.0f;
  for (int j = 0; j < 4; ++j) {
    const float* row = image.ptr<float>(y0 - 1 + j) + x0 - 1;
    const float along = wx[0] * row[0] + wx[1] * row[1] + wx[2] * row[2] + wx[3] * row[3];
    const float slope = dwx[0] * row[0] + dwx[1] * row[1] + dwx[2] * row[2] + dwx[3] * row[3];
    v += wy[j] * along;
    gx += wy[j] * slope;
    gy += dwy[j] * along;
  }
  *value = v;
  *dx = gx;
  *dy = gy;
  return true;
}

}  // namespace

FloatImage::FloatImage(const cv::Mat& image, double smoothing_sigma_px) {
  image.convertTo(value, CV_32F);
  if (smoothing_sigma_px > 0.0) {
    cv::GaussianBlur(value, value, cv::Size(0, 0), smoothing_sigma_px, smoothing_sigma_px,
                     cv::BORDER_REFLECT_101);
  }
}

namespace {

using Vector8d = Eigen::Matrix<double, 8, 1>;
using Matrix8d = Eigen::Matrix<double, 8, 8>;

// Gauss-Newton normal equations h, g of the alignment at the warp
// (c, a, alpha, beta), parameters [a00, a01, a10, a11, cx, cy, alpha, beta];
// false when a sample leaves the image. Accumulated by hand in float (an 8x8
// rank update per pixel through Eigen was most of the tracker's time).
bool NormalEquations(const cv::Mat& image, const std::vector<float>& offset_x,
                     const std::vector<float>& offset_y, const std::vector<float>& values,
                     const Eigen::Vector2d& c, const Eigen::Matrix2d& a, double alpha,
                     double beta, Matrix8d* h, Vector8d* g, double* squares) {
  float hu[36] = {0.0f};
  float gu[8] = {0.0f};
  float sum = 0.0f;
  const float cx = static_cast<float>(c.x()), cy = static_cast<float>(c.y());
  const float a00 = static_cast<float>(a(0, 0)), a01 = static_cast<float>(a(0, 1));
  const float a10 = static_cast<float>(a(1, 0)), a11 = static_cast<float>(a(1, 1));
  const float gain = static_cast<float>(alpha), bias = static_cast<float>(beta);
  for (size_t k = 0; k < values.size(); ++k) {
    const float ox = offset_x[k], oy = offset_y[k];
    float value, gx, gy;
    if (!SampleBicubic(image, cx + a00 * ox + a01 * oy, cy + a10 * ox + a11 * oy, &value, &gx,
                       &gy)) {
      return false;
    }
    const float t = values[k];
    const float residual = value - gain * t - bias;
    const float j[8] = {gx * ox, gx * oy, gy * ox, gy * oy, gx, gy, -t, -1.0f};
    int index = 0;
    for (int row = 0; row < 8; ++row) {
      gu[row] += residual * j[row];
      for (int col = row; col < 8; ++col) hu[index++] += j[row] * j[col];
    }
    sum += residual * residual;
  }
  int index = 0;
  for (int row = 0; row < 8; ++row) {
    (*g)[row] = gu[row];
    for (int col = row; col < 8; ++col) (*h)(row, col) = (*h)(col, row) = hu[index++];
  }
  *squares = sum;
  return true;
}

}  // namespace

bool AlignPatch(const FloatImage& image, int window, const std::vector<Eigen::Vector2d>* base,
                FeatureTracker::Patch* patch, Eigen::Vector2d* centre, double* rms) {
  const int r = window / 2;
  const int n = window * window;
  RIGCAL_CHECK_EQ(static_cast<int>(patch->values.size()), n);
  RIGCAL_CHECK(base == nullptr || static_cast<int>(base->size()) == n);
  // Offsets of the template pixels (or their rotation warp), float.
  std::vector<float> offset_x(n), offset_y(n);
  for (int k = 0; k < n; ++k) {
    offset_x[k] = static_cast<float>(base != nullptr ? (*base)[k].x() : k % window - r);
    offset_y[k] = static_cast<float>(base != nullptr ? (*base)[k].y() : k / window - r);
  }
  Eigen::Matrix2d a = patch->affine;
  Eigen::Vector2d c = *centre;
  double alpha = 1.0, beta = 0.0;
  for (int iteration = 0; iteration < 10; ++iteration) {
    Matrix8d h;
    Vector8d g;
    double squares = 0.0;
    if (!NormalEquations(image.value, offset_x, offset_y, patch->values, c, a, alpha, beta, &h,
                         &g, &squares)) {
      return false;
    }
    *rms = std::sqrt(squares / n);
    const Eigen::LDLT<Matrix8d> ldlt(h);
    if (ldlt.info() != Eigen::Success) return false;
    const Vector8d step = -ldlt.solve(g);
    if (!step.allFinite()) return false;
    a += Eigen::Map<const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>(step.data());
    c += step.segment<2>(4);
    alpha += step[6];
    beta += step[7];
    const double det = a.determinant();
    if (!(det > 0.25 && det < 4.0) || !(alpha > 0.2 && alpha < 5.0)) return false;
    // Converged when the centre moves by less than 1e-3 px and the
    // template's border by less than 1e-2 px.
    if (step.segment<2>(4).norm() < 1e-3 && r * step.head<4>().norm() < 1e-2) break;
  }
  patch->affine = a;
  *centre = c;
  return true;
}

FeatureTracker::FeatureTracker(const Camera& camera, const VisualOdometryOptions& options)
    : camera_(camera), options_(options) {
  rays_.assign(static_cast<size_t>(camera.width) * camera.height,
               Eigen::Vector3d::Constant(std::nan("")));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      Eigen::Vector3d ray;
      if (camera.Unproject(Eigen::Vector2d(u, v), &ray)) rays_[v * camera.width + u] = ray;
    }
  }
}

Eigen::Quaterniond FeatureTracker::FitFrameRotation(const std::vector<cv::Point2f>& forward,
                                                    const std::vector<char>& passed) const {
  std::vector<Eigen::Vector3d> from, to;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (!passed[i]) continue;
    Eigen::Vector3d a, b;
    if (camera_.Unproject(Eigen::Vector2d(points_[i].x, points_[i].y), &a) &&
        camera_.Unproject(Eigen::Vector2d(forward[i].x, forward[i].y), &b)) {
      from.push_back(a);
      to.push_back(b);
    }
  }
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  std::vector<char> use(from.size(), 1);
  for (int pass = 0; pass < 2 && from.size() >= 10; ++pass) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < from.size(); ++i) {
      if (use[i]) m += to[i] * from[i].transpose();
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    rotation = svd.matrixU() * d * svd.matrixV().transpose();
    std::vector<double> angles(from.size());
    for (size_t i = 0; i < from.size(); ++i) angles[i] = (rotation * from[i] - to[i]).norm();
    std::vector<double> sorted = angles;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = 3.0 * sorted[sorted.size() / 2];
    for (size_t i = 0; i < from.size(); ++i) use[i] = angles[i] <= limit;
  }
  return Eigen::Quaterniond(rotation);
}

bool FeatureTracker::RotationWarp(const Patch& patch, const Eigen::Matrix3d& current_from_anchor,
                                  std::vector<Eigen::Vector2d>* offsets) const {
  const int r = options_.patch_window_px / 2;
  offsets->clear();
  Eigen::Vector2d centre;
  const Eigen::Vector3d& ray_centre = rays_[patch.pixel.y() * camera_.width + patch.pixel.x()];
  if (!ray_centre.allFinite() || !camera_.Project(current_from_anchor * ray_centre, &centre)) {
    return false;
  }
  for (int oy = -r; oy <= r; ++oy) {
    for (int ox = -r; ox <= r; ++ox) {
      const Eigen::Vector3d& ray =
          rays_[(patch.pixel.y() + oy) * camera_.width + patch.pixel.x() + ox];
      Eigen::Vector2d pixel;
      if (!ray.allFinite() || !camera_.Project(current_from_anchor * ray, &pixel)) return false;
      offsets->push_back(pixel - centre);
    }
  }
  return true;
}

void FeatureTracker::Detect(int frame, const cv::Mat& image, const FloatImage& smoothed) {
  const int width = image.cols;
  const int height = image.rows;
  const int margin = Margin(options_);
  if (static_cast<int>(points_.size()) >= options_.max_features) return;
  const std::vector<Candidate> candidates = CornerCandidates(image, margin, options_);

  // Minimum-distance test on a grid of cells of that size; quota per bucket.
  const double min_distance = options_.min_feature_distance_px;
  const int cell = std::max(1, static_cast<int>(min_distance));
  const int occupancy_cols = (width + cell - 1) / cell;
  const int occupancy_rows = (height + cell - 1) / cell;
  std::vector<std::vector<cv::Point2f>> occupancy(occupancy_cols * occupancy_rows);
  const int buckets = options_.grid_cols * options_.grid_rows;
  const int quota = (options_.max_features + buckets - 1) / buckets;
  std::vector<int> bucket_count(buckets, 0);
  auto bucket_of = [&](float x, float y) {
    const int bx = std::clamp(static_cast<int>(x * options_.grid_cols / width), 0,
                              options_.grid_cols - 1);
    const int by = std::clamp(static_cast<int>(y * options_.grid_rows / height), 0,
                              options_.grid_rows - 1);
    return by * options_.grid_cols + bx;
  };
  auto occupancy_cell = [&](float x, float y) {
    const int cx = std::clamp(static_cast<int>(x / cell), 0, occupancy_cols - 1);
    const int cy = std::clamp(static_cast<int>(y / cell), 0, occupancy_rows - 1);
    return std::make_pair(cx, cy);
  };
  auto far_enough = [&](float x, float y) {
    const auto [cx, cy] = occupancy_cell(x, y);
    for (int yy = std::max(0, cy - 1); yy <= std::min(occupancy_rows - 1, cy + 1); ++yy) {
      for (int xx = std::max(0, cx - 1); xx <= std::min(occupancy_cols - 1, cx + 1); ++xx) {
        for (const cv::Point2f& p : occupancy[yy * occupancy_cols + xx]) {
          if (std::hypot(p.x - x, p.y - y) < min_distance) return false;
        }
      }
    }
    return true;
  };
  auto occupy = [&](const cv::Point2f& p) {
    const auto [cx, cy] = occupancy_cell(p.x, p.y);
    occupancy[cy * occupancy_cols + cx].push_back(p);
    ++bucket_count[bucket_of(p.x, p.y)];
  };
  for (const cv::Point2f& p : points_) occupy(p);
  int total = static_cast<int>(points_.size());
  for (const Candidate& c : candidates) {
    if (total >= options_.max_features) break;
    const float x = static_cast<float>(c.x);
    const float y = static_cast<float>(c.y);
    if (bucket_count[bucket_of(x, y)] >= quota || !far_enough(x, y)) continue;
    const cv::Point2f p(x, y);
    occupy(p);
    points_.push_back(p);
    ids_.push_back(next_id_++);
    Patch patch;
    patch.frame = frame;
    patch.pixel = Eigen::Vector2i(c.x, c.y);
    const int r = options_.patch_window_px / 2;
    patch.values.reserve(options_.patch_window_px * options_.patch_window_px);
    for (int oy = -r; oy <= r; ++oy) {
      const float* row = smoothed.value.ptr<float>(c.y + oy);
      for (int ox = -r; ox <= r; ++ox) patch.values.push_back(row[c.x + ox]);
    }
    patches_.push_back(std::move(patch));
    ++total;
  }
}

void FeatureTracker::TrackInto(int frame, const std::vector<cv::Mat>& pyramid,
                               const FloatImage& smoothed) {
  const cv::Size window(options_.klt_window_px, options_.klt_window_px);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 1e-3);
  std::vector<cv::Point2f> forward, backward = points_;
  std::vector<uchar> status_forward, status_backward;
  std::vector<float> error;
  cv::calcOpticalFlowPyrLK(pyramid_, pyramid, points_, forward, status_forward, error, window,
                           options_.klt_pyramid_levels, criteria);
  cv::calcOpticalFlowPyrLK(pyramid, pyramid_, forward, backward, status_backward, error, window,
                           options_.klt_pyramid_levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<char> passed(points_.size());
  for (size_t i = 0; i < points_.size(); ++i) {
    const double round_trip = std::hypot(backward[i].x - points_[i].x,
                                         backward[i].y - points_[i].y);
    passed[i] = status_forward[i] && status_backward[i] &&
                round_trip <= options_.max_forward_backward_px;
  }
  rotation_[frame] = (FitFrameRotation(forward, passed) * rotation_[previous_frame_]).normalized();
  has_rotation_[frame] = 1;

  const float margin = static_cast<float>(Margin(options_));
  const cv::Mat& image = smoothed.value;
  std::vector<cv::Point2f> kept_points;
  std::vector<int> kept_ids;
  std::vector<Patch> kept_patches;
  std::vector<Eigen::Vector2d> offsets;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (!passed[i]) continue;
    const Eigen::Vector2d predicted(forward[i].x, forward[i].y);
    Eigen::Vector2d refined = predicted;
    double rms = 0.0;
    Patch& patch = patches_[i];
    const Eigen::Matrix3d current_from_anchor =
        (rotation_[frame] * rotation_[patch.frame].conjugate()).toRotationMatrix();
    if (!RotationWarp(patch, current_from_anchor, &offsets) ||
        !AlignPatch(smoothed, options_.patch_window_px, &offsets, &patch, &refined, &rms) ||
        !(rms <= options_.max_patch_rms) ||
        !((refined - predicted).norm() <= options_.max_refinement_px)) {
      continue;
    }
    if (!(refined.x() >= margin && refined.y() >= margin && refined.x() < image.cols - margin &&
          refined.y() < image.rows - margin)) {
      continue;
    }
    kept_points.emplace_back(static_cast<float>(refined.x()), static_cast<float>(refined.y()));
    kept_ids.push_back(ids_[i]);
    kept_patches.push_back(std::move(patches_[i]));
  }
  points_ = std::move(kept_points);
  ids_ = std::move(kept_ids);
  patches_ = std::move(kept_patches);
}

std::vector<TrackedFeature> FeatureTracker::Process(int frame, const cv::Mat& image,
                                                    int* tracked) {
  RIGCAL_CHECK(image.type() == CV_8UC1) << "FeatureTracker needs an 8-bit one-channel image";
  RIGCAL_CHECK(frame > previous_frame_) << "frames must increase";
  rotation_.resize(frame + 1, Eigen::Quaterniond::Identity());
  has_rotation_.resize(frame + 1, 0);
  const cv::Size window(options_.klt_window_px, options_.klt_window_px);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(image, pyramid, window, options_.klt_pyramid_levels, true);
  const FloatImage smoothed(image, options_.patch_smoothing_px);
  *tracked = 0;
  if (!points_.empty() && !pyramid_.empty()) {
    TrackInto(frame, pyramid, smoothed);
    *tracked = static_cast<int>(points_.size());
  }
  if (!has_rotation_[frame]) {
    // First frame, or nothing to track: continue the chain unchanged.
    if (previous_frame_ >= 0) rotation_[frame] = rotation_[previous_frame_];
    has_rotation_[frame] = 1;
  }
  pyramid_ = std::move(pyramid);
  previous_frame_ = frame;
  Detect(frame, image, smoothed);
  std::vector<TrackedFeature> features(points_.size());
  for (size_t i = 0; i < points_.size(); ++i) {
    features[i].id = ids_[i];
    features[i].pixel = Eigen::Vector2d(points_[i].x, points_[i].y);
  }
  return features;
}

}  // namespace rigcal::vo
