// Front end of the visual odometry: grid-bucketed Shi-Tomasi corners,
// predicted frame to frame by pyramidal KLT with a forward-backward check and
// refined by aligning their first-image template (rotation warp times an
// affine, gain and bias). Private to the odometry module (OpenCV types stay
// out of the public headers).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "rigcal/camera/camera.h"
#include "rigcal/odometry/visual_odometry.h"

namespace rigcal::vo {

struct TrackedFeature {
  int id = -1;              // track id, consecutive from 0 in order of detection
  Eigen::Vector2d pixel;    // pixels, OpenCV convention
};

struct FloatImage;

class FeatureTracker {
 public:
  // Uses the front-end fields of `options` (checked by the caller) and
  // `camera` (images of its size; both must outlive the tracker).
  FeatureTracker(const Camera& camera, const VisualOdometryOptions& options);

  // Tracks the features of the previous processed image into `image` (frame
  // `frame`, increasing; 8-bit, one channel, the camera's size), then detects
  // new corners where the grid has room. Returns all current features;
  // `*tracked` receives the number tracked from the previous image (0 on the
  // first call).
  //
  // Each template is aligned through the warp of the camera's rotation since
  // the template's frame, pi(R_rel pi^-1(.)) (camera model, so lens distortion
  // included), times a residual affine: a plain affine leaves a bias that
  // grows with the viewpoint change and is common to all features (measured
  // 0.02 -> 0.04 px over 1 -> 10 frames on rendered walls, and a 0.3 % scale
  // error of the radtan odometry when its initialisation frames used it). The
  // rotation comes from the tracker itself: per frame, the rotation that best
  // maps the KLT predictions' bearings (Procrustes, residuals above 3x their
  // median refitted), chained; translation parallax biases it by a degree at
  // most, which changes the warp's non-affine part negligibly.
  std::vector<TrackedFeature> Process(int frame, const cv::Mat& image, int* tracked);

  // Ids issued so far (= the next id).
  int NumIds() const { return next_id_; }

  // The image patch of a feature where it was detected and its current warp:
  // pixel = centre + affine * q(offset), q the rotation warp's offsets (or
  // the offset itself).
  struct Patch {
    std::vector<float> values;          // patch_window_px^2, row-major
    Eigen::Matrix2d affine = Eigen::Matrix2d::Identity();
    int frame = -1;                     // frame of the template
    Eigen::Vector2i pixel = Eigen::Vector2i::Zero();  // its centre there (integer pixel)
  };

 private:
  // Appends corners of `image` to points_/ids_ in grid cells below their quota.
  void Detect(int frame, const cv::Mat& image, const FloatImage& smoothed);
  // KLT prediction (forward-backward checked), the frame's chained rotation,
  // and the template alignment of every track into frame `frame`; keeps the
  // tracks that pass.
  void TrackInto(int frame, const std::vector<cv::Mat>& pyramid, const FloatImage& smoothed);
  // Rotation R_current_previous best mapping the bearings of points_ to
  // those of `forward` (where `passed`).
  Eigen::Quaterniond FitFrameRotation(const std::vector<cv::Point2f>& forward,
                                      const std::vector<char>& passed) const;
  // The offsets q(x) = pi(R_rel ray(c + x)) - pi(R_rel ray(c)) of `patch`'s
  // template pixels; false if a ray cannot be projected.
  bool RotationWarp(const Patch& patch, const Eigen::Matrix3d& current_from_anchor,
                    std::vector<Eigen::Vector2d>* offsets) const;

  const Camera& camera_;
  VisualOdometryOptions options_;
  // Chained rotation R_cam(frame)_cam(first frame) of every processed frame.
  std::vector<Eigen::Quaterniond> rotation_;
  std::vector<char> has_rotation_;
  std::vector<Eigen::Vector3d> rays_;   // unit ray of every pixel (row-major), NaN if none
  std::vector<cv::Mat> pyramid_;
  std::vector<cv::Point2f> points_;
  std::vector<int> ids_;
  std::vector<Patch> patches_;   // parallel to points_ / ids_
  int previous_frame_ = -1;
  int next_id_ = 0;
};

// An image converted to CV_32F for AlignPatch, optionally smoothed by a
// Gaussian of `smoothing_sigma_px` (0 = none).
struct FloatImage {
  cv::Mat value;
  explicit FloatImage(const cv::Mat& image, double smoothing_sigma_px = 0.0);
};

// Gauss-Newton alignment of `patch` (template T over the offsets x in
// [-r, r]^2, r = window / 2) to `image`: minimises
//   sum_x (I(c + A x) - alpha T(x) - beta)^2
// with I the bicubic (Keys, a = -0.5) interpolant of the image and its exact
// derivatives (bilinear interpolation biases the centre by ~0.03 px on
// rendered walls, bicubic by about half that),
// over the centre c, the affine A and the photometric gain alpha and bias
// beta, starting from `*centre` and patch->affine (alpha 1, beta 0). On
// success writes c to `*centre`, A to patch->affine and the RMS residual to
// `*rms`; false when a sample leaves the image, the system is singular or A
// or alpha degenerate (det A or alpha outside [0.25, 4] resp. [0.2, 5]).
bool AlignPatch(const FloatImage& image, int window, const std::vector<Eigen::Vector2d>* base,
                FeatureTracker::Patch* patch, Eigen::Vector2d* centre, double* rms);

}  // namespace rigcal::vo
