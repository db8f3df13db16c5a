#include "rigcal/odometry/visual_odometry.h"

#include <chrono>
#include <ctime>
#include <sstream>
#include <unordered_map>

#include "pipeline.h"
#include "rigcal/detection/board_detector.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

template <typename T>
void Require(bool ok, const char* member, const T& value, const char* constraint) {
  if (ok) return;
  std::ostringstream s;
  s << value << " must be " << constraint;
  throw InputError("", std::string("VisualOdometryOptions.") + member, s.str());
}

}  // namespace

const char* VoStatusName(VoStatus status) {
  switch (status) {
    case VoStatus::kOk:
      return "ok";
    case VoStatus::kNoImages:
      return "no_images";
    case VoStatus::kNoTexture:
      return "no_texture";
    case VoStatus::kNoParallax:
      return "no_parallax";
    case VoStatus::kLost:
      return "lost";
  }
  return "unknown";
}

void VisualOdometryOptions::Check() const {
  Require(max_image_pixels > 0, "max_image_pixels", max_image_pixels, "> 0");
  Require(max_features > 0, "max_features", max_features, "> 0");
  Require(grid_cols >= 1, "grid_cols", grid_cols, ">= 1");
  Require(grid_rows >= 1, "grid_rows", grid_rows, ">= 1");
  Require(min_feature_distance_px >= 1.0, "min_feature_distance_px", min_feature_distance_px,
          ">= 1");
  Require(min_corner_eigenvalue > 0.0, "min_corner_eigenvalue", min_corner_eigenvalue, "> 0");
  Require(corner_quality >= 0.0 && corner_quality < 1.0, "corner_quality", corner_quality,
          "in [0, 1)");
  Require(klt_window_px >= 5 && klt_window_px % 2 == 1, "klt_window_px", klt_window_px,
          "odd and >= 5");
  Require(klt_pyramid_levels >= 0, "klt_pyramid_levels", klt_pyramid_levels, ">= 0");
  Require(max_forward_backward_px > 0.0, "max_forward_backward_px", max_forward_backward_px,
          "> 0");
  Require(patch_window_px >= 5 && patch_window_px % 2 == 1, "patch_window_px", patch_window_px,
          "odd and >= 5");
  Require(patch_smoothing_px >= 0.0, "patch_smoothing_px", patch_smoothing_px, ">= 0");
  Require(max_patch_rms > 0.0, "max_patch_rms", max_patch_rms, "> 0");
  Require(max_refinement_px > 0.0, "max_refinement_px", max_refinement_px, "> 0");
  Require(min_features >= 8, "min_features", min_features, ">= 8");
  Require(init_min_parallax_deg > 0.0, "init_min_parallax_deg", init_min_parallax_deg, "> 0");
  Require(init_min_rotation_residual_px > 0.0, "init_min_rotation_residual_px",
          init_min_rotation_residual_px, "> 0");
  Require(init_min_points >= 8, "init_min_points", init_min_points, ">= 8");
  Require(ransac_threshold_px > 0.0, "ransac_threshold_px", ransac_threshold_px, "> 0");
  Require(min_triangulation_parallax_deg > 0.0, "min_triangulation_parallax_deg",
          min_triangulation_parallax_deg, "> 0");
  Require(max_reprojection_px > 0.0, "max_reprojection_px", max_reprojection_px, "> 0");
  Require(min_pnp_inliers >= 6, "min_pnp_inliers", min_pnp_inliers, ">= 6");
  Require(keyframe_parallax_deg > 0.0, "keyframe_parallax_deg", keyframe_parallax_deg, "> 0");
  Require(keyframe_tracked_ratio > 0.0 && keyframe_tracked_ratio < 1.0, "keyframe_tracked_ratio",
          keyframe_tracked_ratio, "in (0, 1)");
  Require(max_keyframe_gap >= 1, "max_keyframe_gap", max_keyframe_gap, ">= 1");
  Require(window_keyframes >= 2, "window_keyframes", window_keyframes, ">= 2");
  Require(huber_px > 0.0, "huber_px", huber_px, "> 0");
  Require(window_iterations >= 1, "window_iterations", window_iterations, ">= 1");
  Require(final_iterations >= 1, "final_iterations", final_iterations, ">= 1");
  Require(final_outlier_sigmas > 0.0, "final_outlier_sigmas", final_outlier_sigmas, "> 0");
}

VisualOdometryResult RunMonocularOdometry(const Camera& camera,
                                          const std::vector<std::string>& frame_ids,
                                          const std::vector<std::string>& image_paths,
                                          const VisualOdometryOptions& options) {
  if (frame_ids.size() != image_paths.size()) {
    std::ostringstream s;
    s << image_paths.size() << " image paths for " << frame_ids.size() << " frame ids";
    throw InputError("", "image_paths", s.str());
  }
  camera.Check();
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  VisualOdometryResult result;
  result.frame_ids = frame_ids;
  const int count = static_cast<int>(frame_ids.size());
  vo::Pipeline pipeline(camera, options, count);
  for (int i = 0; i < count; ++i) {
    // The detector's reader: a truncated PNG or JPEG is skipped here as it
    // is there (imread would decode its first part and fill the rest grey).
    cv::Mat image;
    std::string problem;
    if (!ReadGrayImage(image_paths[i], &image, &problem, options.max_image_pixels)) {
      result.skipped_images.push_back(image_paths[i] + ": not a readable image (" + problem + ")");
      continue;
    }
    if (image.cols != camera.width || image.rows != camera.height) {
      std::ostringstream s;
      s << image_paths[i] << ": " << image.cols << "x" << image.rows << " pixels, the camera is "
        << camera.width << "x" << camera.height;
      result.skipped_images.push_back(s.str());
      continue;
    }
    if (!pipeline.AddFrame(i, image)) break;
  }
  pipeline.Finish(frame_ids, &result);
  if (!result.skipped_images.empty()) {
    result.message += "; " + std::to_string(result.skipped_images.size()) +
                      " images skipped (first: " + result.skipped_images.front() + ")";
  }
  result.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.stats.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return result;
}

CameraMotions VisualOdometryMotions(
    const VisualOdometryResult& result,
    const std::vector<std::pair<std::string, std::string>>& frame_pairs,
    const VoMotionsOptions& options, std::vector<std::pair<std::string, std::string>>* skipped) {
  RIGCAL_CHECK(result.IsUsable()) << "visual odometry result has status "
                                  << VoStatusName(result.status) << ": " << result.message;
  RIGCAL_CHECK(options.scale_sigma >= 0.0) << "VoMotionsOptions.scale_sigma "
                                           << options.scale_sigma << " must be >= 0";
  const int n = static_cast<int>(result.cov_frames.size());
  const Eigen::MatrixXd& pose_cov = options.covariance == VoCovarianceModel::kIndependent
                                        ? result.pose_cov_independent
                                        : result.pose_cov;
  RIGCAL_CHECK(pose_cov.rows() == 6 * n && pose_cov.cols() == 6 * n);
  std::unordered_map<std::string, int> block_of;
  std::vector<PoseWithCovariance> poses(n);
  for (int l = 0; l < n; ++l) {
    const int f = result.cov_frames[l];
    block_of.emplace(result.frame_ids[f], l);
    poses[l].pose = result.T_world_cam[f];
    poses[l].cov = pose_cov.block<6, 6>(6 * l, 6 * l);
  }
  std::vector<std::pair<int, int>> pairs;
  std::vector<std::pair<std::string, std::string>> kept;
  for (const auto& pair : frame_pairs) {
    const auto from = block_of.find(pair.first);
    const auto to = block_of.find(pair.second);
    if (from == block_of.end() || to == block_of.end() || from->second == to->second) {
      if (skipped != nullptr) skipped->push_back(pair);
      continue;
    }
    pairs.emplace_back(from->second, to->second);
    kept.push_back(pair);
  }
  CameraMotions motions = MotionsFromBoardPoses(poses, pairs, pose_cov);
  motions.frame_pairs = kept;
  if (options.scale_sigma > 0.0 && !pairs.empty()) {
    // A global rescaling by (1 + e) moves motion k by the left perturbation [0; e t_k].
    Eigen::VectorXd s = Eigen::VectorXd::Zero(6 * pairs.size());
    for (size_t k = 0; k < pairs.size(); ++k) {
      s.segment<3>(6 * k + 3) = motions.motions[k].pose.translation;
    }
    motions.joint_cov += options.scale_sigma * options.scale_sigma * s * s.transpose();
    for (size_t k = 0; k < pairs.size(); ++k) {
      motions.motions[k].cov = motions.joint_cov.block<6, 6>(6 * k, 6 * k);
    }
  }
  return motions;
}

}  // namespace rigcal
