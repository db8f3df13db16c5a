// Monocular visual odometry: one camera's poses, up to one unknown scale, from
// an image sequence of a textured scene, and its relative motions with
// covariances for Model C (AX=XB) when the camera sees no board.
//
// Frames and units (README, "Conventions"):
//  - World frame w = the camera frame at the first initialisation frame
//    (stats.init_from): T_world_cam of that frame is the identity.
//  - VO unit: the distance between the camera centres of the two
//    initialisation frames (stats.init_from, stats.init_to) after the final
//    bundle adjustment is exactly 1. Every translation and point is in this
//    unit (metres = VO units * an unknown scale, one per sequence).
//  - Motions M_c'c = T_cam(from)_cam(to) = T_world_cam(from)^-1 T_world_cam(to),
//    as board odometry (pose/board_odometry.h).
//
// Algorithm:
//  1. Front end (OpenCV): Shi-Tomasi corners (minimum eigenvalue of the 5x5
//     structure tensor, absolute threshold) spread over a grid (at least
//     min_feature_distance_px apart, so that their templates hardly overlap
//     and their errors stay independent), predicted frame to frame by
//     pyramidal KLT (cv::calcOpticalFlowPyrLK) with a forward-backward check,
//     then refined by a Gauss-Newton alignment of the feature's template from
//     the image where it was detected (anchored: no frame-to-frame drift;
//     translation-only frame-to-frame KLT drifts ~0.1 px per frame under the
//     1-4 deg rotations between frames, measured on rendered walls). The warp
//     is the camera rotation's (through the camera model, distortion
//     included; the rotation is fitted per frame to the KLT predictions and
//     chained) times an affine, with gain and bias. The grid is topped up
//     every frame. Each feature has a track id; one track = one map point.
//  2. Initialisation on undistorted normalised points (Camera::UnprojectToNormalized):
//     cv::findEssentialMat (RANSAC, K = I, threshold ransac_threshold_px / f)
//     and cv::recoverPose between a reference frame and each later frame until
//     the median rotation-compensated parallax angle of the inliers reaches
//     init_min_parallax_deg (and the best pure rotation fails to explain the
//     flow by init_min_rotation_residual_px); then triangulation with
//     cheirality, parallax and reprojection checks, and a two-view adjustment.
//  3. Tracking: cv::solvePnPRansac on normalised points against the map, then
//     a motion-only adjustment in pixels. Keyframes by parallax, tracked ratio
//     or frame count; at each keyframe new points are triangulated (linear,
//     all localised observations) and a windowed bundle adjustment over the
//     last window_keyframes keyframes runs (the oldest of them and all older
//     keyframes that see the window's points held fixed).
//  4. Final global bundle adjustment over ALL localised frames (keyframes and
//     the others, so that every frame's pose and every pair's covariance come
//     from one adjustment), outlier rejection, and a second adjustment; gauge:
//     the init_from pose fixed, the scale set afterwards by the initial
//     baseline (exact similarity rescaling, which leaves the residuals unchanged).
//  All adjustments: pixel reprojection residuals through rigcal's camera model
//  (camera_models.h), Huber loss (huber_px), Ceres Levenberg-Marquardt.
//
// Covariance: first order, from the final adjustment at its solution (Huber
// IRLS weights), points eliminated by the Schur complement: the joint 6L x 6L
// covariance of the L localised frames' T_world_cam (left perturbation
// [omega; v] in the world frame, VO units) in the gauge above: the init_from
// pose has zero covariance and the initial baseline's length has zero
// variance (bordered-system inverse C0 of the Schur complement). Default
// (pose_cov): the track-clustered sandwich C0 M C0, M = sum over tracks of
// u u^T, u = the track's pose-gradient contribution J^T r: it lets the pixel
// errors of one track be correlated in any way (KLT errors are: they vary
// slowly along a track) and assumes only that different tracks are
// independent. pose_cov_independent: sigma^2 C0 with independent pixel
// errors, sigma^2 = sum r^2 / (2 N_obs - (6 L + 3 P - 7)); it is too small
// for motions between distant frames (see the tests).
// Relative motions are independent of the SE(3) part of the gauge; their
// translation covariances depend on the scale gauge, i.e. they are honest for
// the VO unit defined above. A consumer that estimates the scale (Model C with
// a free scale) is, to first order, invariant to the scale gauge.
//
// Measured (tests/odometry, rendered 100-frame room sequences, EuRoC-like
// 752x480 pinhole and radtan cameras, noise 2 grey levels, blur 0.5 px):
// motion rotation errors 0.002-0.004 deg median, translation 0.1 % after one
// scale, NEES of the 6-dof motion covariances 6-8 (pinhole and radtan,
// consecutive and 10-20 frames apart), 8-14 with pose_cov_independent.
//
// Determinism: OpenCV's RANSAC uses a fixed internal seed (results do not
// change with cv::setRNGSeed), KLT and corner detection are parallel per
// point / pixel only, and Ceres runs on one thread, so the result does not
// depend on cv::getNumThreads() (tested).
#pragma once

#include "rigcal/detection/board_detector.h"

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rigcal/camera/camera.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/pose/board_odometry.h"

namespace rigcal {

enum class VoStatus {
  kOk,           // initialised and tracked to the last readable frame
  kNoImages,     // fewer than two readable images
  kNoTexture,    // no frame has min_features trackable corners
  kNoParallax,   // no frame pair had enough parallax to initialise (no translation)
  kLost,         // initialised, then tracking was lost; frames before the loss are valid
};
// "ok", "no_images", "no_texture", "no_parallax", "lost".
const char* VoStatusName(VoStatus status);

struct VisualOdometryOptions {
  // Images with more pixels are skipped without decoding (ReadGrayImage). > 0.
  long long max_image_pixels = kDefaultMaxImagePixels;
  // --- Front end ---
  // Features kept per frame (grid-bucketed). > 0.
  int max_features = 400;
  // Bucketing grid (cells across, down). >= 1 each.
  int grid_cols = 8;
  int grid_rows = 6;
  // Minimum distance between features, pixels (>= 1); about the template
  // size, so that neighbouring tracks' errors are nearly independent (with 12
  // the radtan room sequence's motion NEES rose from 7-8 to 8-11).
  double min_feature_distance_px = 22.0;
  // Absolute corner threshold: minimum eigenvalue of the 5x5 mean structure
  // tensor of Sobel gradients, (grey levels / pixel)^2. > 0. Sensor noise of
  // sigma 2 grey levels gives ~0.2; textured surfaces 20-1000.
  double min_corner_eigenvalue = 4.0;
  // Relative corner threshold: also >= this times the image's strongest corner. [0, 1).
  double corner_quality = 0.005;
  // KLT window (odd, >= 5) and pyramid levels above the base (>= 0).
  int klt_window_px = 21;
  int klt_pyramid_levels = 3;
  // Forward-backward check of the KLT prediction: a track is kept only if
  // tracking it back lands within this of its start, pixels. > 0.
  double max_forward_backward_px = 0.5;
  // Anchored template refinement of every tracked position (patch_window_px
  // square template, odd, >= 5) against the feature's first image: a track
  // is dropped when the alignment's RMS residual after its gain/bias fit
  // exceeds max_patch_rms grey levels (> 0), or when it moves the KLT
  // prediction by more than max_refinement_px (> 0) pixels.
  int patch_window_px = 21;
  double max_patch_rms = 12.0;
  double max_refinement_px = 2.0;
  // Gaussian smoothing (sigma, pixels, >= 0) of the images the templates are
  // taken from and aligned to. Measured on the rendered room: 0.7 lowers the
  // motion errors by ~25 % but the errors' correlation grows more than the
  // covariance sees (NEES 6-8 -> 6.5-9), so it is off by default.
  double patch_smoothing_px = 0.0;
  // Fewer trackable corners than this in a frame: the frame has no texture. >= 8.
  int min_features = 40;

  // --- Initialisation ---
  // Median rotation-compensated parallax (degrees) of the essential-matrix
  // inliers needed to initialise. > 0.
  double init_min_parallax_deg = 2.0;
  // The best pure rotation between the two frames must leave a median
  // residual of at least this, pixels (> 0): otherwise the motion is taken as
  // a rotation (no parallax). Measured: ~0.03 px for a pure rotation and
  // ~1 px at a 2 deg parallax on the rendered room.
  double init_min_rotation_residual_px = 0.4;
  // Essential-matrix inliers and triangulated points needed. >= 8.
  int init_min_points = 60;
  // RANSAC threshold (essential matrix, PnP), pixels; divided by the mean
  // focal length on the normalised plane. > 0.
  double ransac_threshold_px = 1.0;

  // --- Map and tracking ---
  // A point is triangulated only if its rays span at least this angle, degrees. > 0.
  double min_triangulation_parallax_deg = 0.5;
  // Observations with a reprojection error above this are outliers, pixels. > 0.
  double max_reprojection_px = 2.0;
  // Fewer PnP inliers than this: tracking is lost. >= 6.
  int min_pnp_inliers = 20;
  // New keyframe when the median parallax to the last keyframe reaches this
  // (degrees, > 0), when the share of its map points still tracked falls
  // below keyframe_tracked_ratio ((0, 1)), or after max_keyframe_gap frames (>= 1).
  double keyframe_parallax_deg = 3.0;
  double keyframe_tracked_ratio = 0.7;
  int max_keyframe_gap = 8;

  // --- Adjustment ---
  // Keyframes in the sliding window (>= 2), Huber threshold (pixels, > 0),
  // Levenberg-Marquardt iterations of the window and of the final adjustment (>= 1).
  int window_keyframes = 8;
  double huber_px = 1.0;
  int window_iterations = 10;
  int final_iterations = 50;
  // Final outlier rejection: observations whose reprojection error exceeds
  // final_outlier_sigmas times the robust pixel sigma (1.4826 * median |r_i|,
  // per axis) are removed before the second final adjustment. > 0.
  double final_outlier_sigmas = 5.0;

  // Throws InputError (field = "VisualOdometryOptions.<member>") for a value
  // out of range.
  void Check() const;
};

// Track statistics for the report.
struct VoTrackStats {
  int frames_total = 0;        // frames given
  int frames_read = 0;         // readable images
  int frames_localised = 0;    // frames with a pose
  int keyframes = 0;
  int map_points = 0;          // points in the final adjustment
  int observations = 0;        // observations in the final adjustment
  // Features tracked from the previous frame, over the frames after the first
  // readable one: median and minimum.
  double median_tracked_features = 0.0;
  int min_tracked_features = 0;
  // RMS of the final reprojection residuals, pixels (inliers), and the pixel
  // sigma pose_cov_independent is scaled with (pose_cov uses the residuals
  // of each track directly).
  double reprojection_rms_px = 0.0;
  double pixel_sigma_px = 0.0;
  // Initialisation pair (frame ids), its median rotation-compensated parallax, degrees.
  std::string init_from;
  std::string init_to;
  double init_parallax_deg = 0.0;
  // Scale facts, VO units: median depth of the points in the frames that see
  // them (its inverse is the median inverse depth) and the path length of the
  // camera centres over the localised frames.
  double median_point_depth = 0.0;
  double path_length = 0.0;
  // Relative standard deviation of the distance between the camera centres of
  // the first and last localised frames, given the gauge (how well the
  // initial baseline's scale carries over the sequence).
  double end_to_end_relative_sigma = 0.0;
  // Wall time and process CPU time (std::clock, all threads) of
  // RunMonocularOdometry, seconds.
  double seconds = 0.0;
  double cpu_seconds = 0.0;
};

struct VisualOdometryResult {
  VoStatus status = VoStatus::kNoImages;
  // One sentence for people; names frames (ids) and the figures that decided.
  std::string message;
  // Per frame, in the order given.
  std::vector<std::string> frame_ids;
  std::vector<Rigid3> T_world_cam;   // identity where not localised
  std::vector<bool> localised;
  std::vector<bool> keyframe;
  // Unreadable or wrongly sized images, "path: reason", in frame order.
  std::vector<std::string> skipped_images;
  // Features tracked from the previous frame, per frame (0 for the first and unreadable ones).
  std::vector<int> tracked_features;
  // RMS of each frame's reprojection residuals in the final adjustment (its inlier
  // observations of good points), pixels, per frame; -1 where not localised (or localised
  // without a residual in the final adjustment).
  std::vector<double> reprojection_rms_px;
  VoTrackStats stats;
  // Joint covariance of the localised frames' T_world_cam (6L x 6L, left
  // perturbation [omega; v], world frame, VO units) in the gauge of the file
  // comment; block l belongs to frame cov_frames[l] (index into frame_ids).
  // pose_cov: track-clustered (errors of one track correlated, see the file
  // comment); pose_cov_independent: independent pixel errors of one sigma.
  Eigen::MatrixXd pose_cov;
  Eigen::MatrixXd pose_cov_independent;
  std::vector<int> cov_frames;

  // True when poses (and pose_cov) are available: status kOk or kLost.
  bool IsUsable() const { return status == VoStatus::kOk || status == VoStatus::kLost; }
};

// Runs the odometry on grayscale (or colour, converted) 8-bit images read
// with cv::imread; image_paths[i] is frame frame_ids[i], frames in time order.
// `camera` holds the calibrated intrinsics (checked; images must have its
// size). Unreadable or wrongly sized images are skipped (their frames are not
// localised) and listed in skipped_images. Expected failures come back as a
// status with a message, never as an exception; InputError for inconsistent
// arguments (sizes of the two vectors differ, bad camera, options out of range).
VisualOdometryResult RunMonocularOdometry(const Camera& camera,
                                          const std::vector<std::string>& frame_ids,
                                          const std::vector<std::string>& image_paths,
                                          const VisualOdometryOptions& options = {});

enum class VoCovarianceModel {
  kTrackClustered,  // VisualOdometryResult::pose_cov (default)
  kIndependent,     // VisualOdometryResult::pose_cov_independent
};

struct VoMotionsOptions {
  // Which pose covariance the motions' covariance is propagated from.
  VoCovarianceModel covariance = VoCovarianceModel::kTrackClustered;
  // Relative standard deviation of a scale prior added to the motions' joint
  // covariance: joint += scale_sigma^2 s s^T, s = [0; t_0; 0; t_1; ...] (the
  // motions' change under a global rescaling). 0 = the exact gauge of the file
  // comment, in which the joint covariance is singular (rank one less) when
  // the pairs' graph connects the two initialisation frames (the initial
  // baseline is exactly 1). A consumer that estimates a free scale (Model C)
  // can pass any value > 0 (e.g. 1) to get a positive definite covariance: to
  // first order its estimate does not depend on it. >= 0.
  double scale_sigma = 0.0;
};

// The motions of `frame_pairs` (frame ids, from -> to) with their covariances
// from result.pose_cov (or pose_cov_independent, see options): CameraMotions
// (pose/board_odometry.h) with motions[k] = M_c'c = T_cam(from)_cam(to) in VO
// units, each cov the 6x6 diagonal block of the 6K x 6K
// joint_cov = D pose_cov D^T (+ the scale prior), D as in board odometry.
// Pairs naming an unknown or unlocalised frame, or a frame twice, are left
// out and, when `skipped` is given, appended to it; frame_pairs of the result
// lists the pairs kept, in order. The joint covariance is positive definite
// when the kept pairs form no cycle and either scale_sigma > 0 or the pairs
// do not connect the initialisation frames. Requires result.IsUsable()
// (CheckError otherwise).
CameraMotions VisualOdometryMotions(
    const VisualOdometryResult& result,
    const std::vector<std::pair<std::string, std::string>>& frame_pairs,
    const VoMotionsOptions& options = {},
    std::vector<std::pair<std::string, std::string>>* skipped = nullptr);

}  // namespace rigcal
