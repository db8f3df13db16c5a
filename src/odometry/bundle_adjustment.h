// Adjustments of the visual odometry (Ceres, pixel residuals of
// point_reprojection_error.h, Huber loss) and the gauge-fixed joint pose
// covariance of the final adjustment. Private to the odometry module.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "rigcal/camera/camera.h"
#include "vo_map.h"

namespace rigcal::vo {

struct AdjustmentOptions {
  double huber_px = 1.0;     // Huber threshold, pixels
  int max_iterations = 10;   // Levenberg-Marquardt iterations
};

struct AdjustmentSummary {
  int residuals = 0;          // observations used
  double initial_rms_px = 0.0;
  double final_rms_px = 0.0;
  bool usable = false;        // Ceres returned a usable solution
};

// Reprojection error |pi(T_cam_world p) - pixel| of `observation` of `track`
// in `frame`, pixels; +infinity when the point is behind the camera.
double ReprojectionError(const Camera& camera, const Frame& frame, const Track& track,
                         const Observation& observation);

// Adjusts the poses of `variable_frames` and (unless fix_points) the points of
// `tracks` (ids, good points) on their inlier observations in
// variable_frames and fixed_frames (whose poses stay constant). All frames
// must be localised. Ceres on one thread (deterministic).
AdjustmentSummary BundleAdjust(const Camera& camera, const std::vector<int>& variable_frames,
                               const std::vector<int>& fixed_frames,
                               const std::vector<int>& tracks, bool fix_points,
                               const AdjustmentOptions& options, Map* map);

// Motion-only adjustment of `frame`'s pose on its inlier observations of good
// points (points fixed).
AdjustmentSummary RefinePose(const Camera& camera, int frame, const AdjustmentOptions& options,
                             Map* map);

struct PoseCovariance {
  // 6L x 6L over the left perturbations [omega; v] of T_world_cam of
  // frames[0..L-1], world frame; the origin's block is zero and the baseline
  // origin -> scale frame has zero length variance. Two estimates:
  //  - independent: sigma^2 C0, pixel errors independent with one sigma;
  //  - clustered: C0 M C0 (track-clustered sandwich), pixel errors of one
  //    track correlated in any way, tracks independent.
  Eigen::MatrixXd independent;
  Eigen::MatrixXd clustered;
  double sigma_px = 0.0;      // pixel sigma of `independent`
  double rms_px = 0.0;        // RMS of the residuals used
  std::vector<double> frame_rms_px;  // per frames[l]: RMS of its residuals (-1 without any)
  int observations = 0;
  int points = 0;
};

// Covariance of the poses of `frames` from the inlier observations of good
// points (Huber IRLS weights w at the current state), to first order:
//  - Gauss-Newton information with the points eliminated (Schur complement)
//    S = sum_t [J_c,t^T W J_c,t - J_c,t^T W J_p,t (J_p,t^T W J_p,t)^-1 J_p,t^T W J_c,t],
//    transported to T_world_cam perturbations and inverted in the gauge
//    (pose of frames[origin] fixed, |c(frames[scale]) - c(frames[origin])|
//    fixed) by the bordered system [S g; g^T 0]: C0 = the top-left block.
//  - independent = sigma^2 C0, sigma^2 = sum w r^2 / (2 N - (6 L + 3 P - 7)),
//    or fixed_sigma_px^2 when that is > 0.
//  - clustered = f C0 M C0, M = sum_t u_t u_t^T with u_t = J_c,t^T W r_t the
//    track's share of the pose gradient (its residuals are orthogonal to its
//    point's Jacobian at the optimum, so u_t is what its errors do to the
//    poses), f = 2 N / (2 N - (6 L - 7)) the small-sample factor for the
//    pose parameters (Liang-Zeger cluster-robust covariance). KLT errors vary slowly along a
//    track (measured ~0.04 px, correlated over tens of frames on rendered
//    walls), which independent noise would count as fresh information in
//    every frame.
// Points with fewer than two observations in `frames` are left out.
// Requires origin != scale and distinct centres.
PoseCovariance ComputePoseCovariance(const Camera& camera, const Map& map,
                                     const std::vector<int>& frames, int origin, int scale,
                                     double huber_px, double fixed_sigma_px = 0.0);

// Variance of |c_b - c_a| under the joint covariance `cov` of T_world_cam
// perturbations (blocks a and b), with centres c_a, c_b.
double DistanceVariance(const Eigen::MatrixXd& cov, int a, int b, const Eigen::Vector3d& c_a,
                        const Eigen::Vector3d& c_b);

}  // namespace rigcal::vo
