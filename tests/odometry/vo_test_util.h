// Accuracy and consistency figures of visual odometry motions against ground
// truth, for the odometry tests.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rigcal/geometry/rigid3.h"
#include "rigcal/odometry/visual_odometry.h"

namespace rigcal::testing {

struct MotionErrors {
  int count = 0;
  double median_rotation_deg = 0.0;   // angle of M_est^-1 M_true
  double max_rotation_deg = 0.0;
  double median_direction_deg = 0.0;  // angle between the translation directions
  // Least-squares scale s minimising sum |s t_est - t_true|^2 (metres per VO
  // unit), and the translation errors after it, relative to |t_true|.
  double ls_scale = 0.0;
  double median_relative_translation = 0.0;
  double rms_translation_m = 0.0;
  // NEES e^T cov^-1 e per motion, e = Log(M_est M_gauge^-1), with M_gauge the
  // true motion in the VO gauge (metres divided by the true initial baseline);
  // mean over the motions except the initialisation pair itself (whose
  // covariance is singular in that gauge).
  double mean_nees = 0.0;
  double mean_nees_rotation = 0.0;     // 3-dof part (rotation block only)
};

// `frame_pairs` index `truth` (T_world_cam, metres) through result.frame_ids.
MotionErrors EvaluateMotions(const VisualOdometryResult& result,
                             const std::vector<std::pair<std::string, std::string>>& frame_pairs,
                             const std::vector<Rigid3>& truth,
                             VoCovarianceModel model = VoCovarianceModel::kTrackClustered);

// Pairs (i, i + step) of frame ids, i = 0, stride, 2 stride, ... while i + step < ids.size().
std::vector<std::pair<std::string, std::string>> FramePairs(const std::vector<std::string>& ids,
                                                            int step, int stride);

std::string Describe(const MotionErrors& e);

}  // namespace rigcal::testing
