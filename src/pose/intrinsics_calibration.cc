#include "rigcal/pose/intrinsics_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include <ceres/ceres.h>
#include <opencv2/calib3d.hpp>

#include "planar_pnp.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/estimation/marginal_covariance.h"
#include "rigcal/pose/reprojection_error.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

// One board in one frame: the unit the adjustment gives a pose.
struct View {
  std::string frame_id;
  const BoardObservation* observation = nullptr;
  std::array<double, 7> pose{};
  double rms_px = 0.0;
};

void Reject(const View& view, const std::string& reason, IntrinsicsCalibrationResult* result) {
  result->rejected.push_back({view.frame_id, view.observation->board_id, reason, view.rms_px});
}

// Closed-form initial pinhole camera (cv::initCameraMatrix2D), zero distortion.
bool InitialCamera(CameraModelId model_id, int width, int height, const std::vector<View>& views,
                   Camera* camera) {
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  for (const View& view : views) {
    object_points.emplace_back();
    image_points.emplace_back();
    for (const CornerObservation& c : view.observation->corners) {
      object_points.back().emplace_back(static_cast<float>(c.point_in_board.x()),
                                        static_cast<float>(c.point_in_board.y()), 0.0f);
      image_points.back().emplace_back(static_cast<float>(c.pixel.x()),
                                       static_cast<float>(c.pixel.y()));
    }
  }
  cv::Mat k;
  try {
    k = cv::initCameraMatrix2D(object_points, image_points, cv::Size(width, height), 0.0);
  } catch (const cv::Exception&) {
    return false;
  }
  camera->model_id = model_id;
  camera->width = width;
  camera->height = height;
  camera->params.assign(CameraModelNumParams(model_id), 0.0);
  camera->params[0] = k.at<double>(0, 0);
  camera->params[1] = k.at<double>(1, 1);
  camera->params[2] = k.at<double>(0, 2);
  camera->params[3] = k.at<double>(1, 2);
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(camera->params[i])) return false;
  }
  return camera->params[0] > 0.0 && camera->params[1] > 0.0;
}

// Median over `views` (at most 25, evenly spread) of the per-view RMS after a
// planar PnP and a short pose refinement under `camera`; views that fail count
// as the image width.
double MedianPoseRms(const Camera& camera, const std::vector<View>& views) {
  const size_t step = std::max<size_t>(1, views.size() / 25);
  std::vector<double> rms;
  for (size_t k = 0; k < views.size(); k += step) {
    const std::vector<CornerObservation>& corners = views[k].observation->corners;
    Rigid3 T;
    Eigen::VectorXd residuals;
    if (internal::PlanarPnp(camera, corners, &T) && internal::RefinePose(camera, corners, {}, 10, &T) &&
        internal::ResidualsAndJacobian(camera, corners, T, &residuals, nullptr)) {
      rms.push_back(std::sqrt(residuals.squaredNorm() / corners.size()));
    } else {
      rms.push_back(camera.width);
    }
  }
  std::nth_element(rms.begin(), rms.begin() + rms.size() / 2, rms.end());
  return rms[rms.size() / 2];
}

// Starts of the wide-angle models: these models have more than one basin (a double-sphere
// lens seen to 80 degrees is fitted within 0.05 px by xi = -0.18, alpha = 0.59 and by
// xi = 0.31, alpha = 0.72 at a focal length 60% longer), so the calibration is run from
// each start and the best fit kept.
constexpr int kWideModelStarts = 3;

// Initial wide-angle camera (omni, ds, eucm) for start `preset`: the model's parameters at
// a stereographic-like lens (preset 0: omni xi = 1; ds xi = 0, alpha = 0.5; eucm alpha =
// 0.5, beta = 1) or beside it (presets 1, 2), the principal point at the image centre, and
// the focal length that fits the views best over a geometric grid from 0.1 to 3 image
// widths. initCameraMatrix2D's homographies do not hold on fisheye images, so it is not
// used.
bool InitialWideCamera(CameraModelId model_id, int width, int height,
                       const std::vector<View>& views, int preset, Camera* camera) {
  Camera candidate;
  candidate.model_id = model_id;
  candidate.width = width;
  candidate.height = height;
  candidate.params.assign(CameraModelNumParams(model_id), 0.0);
  candidate.params[2] = 0.5 * (width - 1);
  candidate.params[3] = 0.5 * (height - 1);
  double axis_scale = 1.0;  // fx over the focal length on the axis (pixels per unit of x / z)
  if (model_id == CameraModelId::kOmniRadtan || model_id == CameraModelId::kOmni) {
    const double xi[kWideModelStarts] = {1.0, 0.5, 1.6};
    candidate.params[4] = xi[preset];
    axis_scale = 1.0 + xi[preset];  // u = fx x / (z + xi d), d = z on the axis
  } else if (model_id == CameraModelId::kDoubleSphere) {
    const double xi[kWideModelStarts] = {0.0, -0.2, 0.3};
    const double alpha[kWideModelStarts] = {0.5, 0.58, 0.7};
    candidate.params[4] = xi[preset];
    candidate.params[5] = alpha[preset];
    axis_scale = 1.0 + xi[preset];
  } else if (model_id == CameraModelId::kExtendedUnified) {
    const double alpha[kWideModelStarts] = {0.5, 0.62, 0.75};
    candidate.params[4] = alpha[preset];
    candidate.params[5] = 1.0;
  }
  double best_rms = std::numeric_limits<double>::infinity();
  constexpr int kSteps = 32;
  for (int i = 0; i < kSteps; ++i) {
    const double f = width * 0.1 * std::pow(30.0, i / (kSteps - 1.0));
    candidate.params[0] = candidate.params[1] = axis_scale * f;
    const double rms = MedianPoseRms(candidate, views);
    if (rms < best_rms) {
      best_rms = rms;
      *camera = candidate;
    }
  }
  return std::isfinite(best_rms) && best_rms < width;
}

// The views with at least half the corners of the fullest one: glimpses of a board at the
// image edge (a few tags of a second board, say) can make the closed form's homographies
// degenerate; it is retried on these when it fails on all views.
std::vector<View> BestViews(const std::vector<View>& views) {
  int most = 0;
  for (const View& v : views) most = std::max(most, v.observation->NumCorners());
  std::vector<View> best;
  for (const View& v : views) {
    if (2 * v.observation->NumCorners() >= most) best.push_back(v);
  }
  return best;
}

// Per-view RMS (plain pixels) under `camera`.
void UpdateRms(const Camera& camera, std::vector<View>* views) {
  for (View& view : *views) {
    Eigen::VectorXd residuals;
    if (!internal::ResidualsAndJacobian(camera, view.observation->corners,
                                        UnpackRigid3(view.pose.data()), &residuals, nullptr)) {
      view.rms_px = std::numeric_limits<double>::infinity();
      continue;
    }
    view.rms_px = std::sqrt(residuals.squaredNorm() / view.observation->NumCorners());
  }
}

// Bundle adjustment of camera->params and every view's pose. Fills `covariance` when asked.
bool Adjust(const IntrinsicsCalibrationOptions& options, bool with_covariance, Camera* camera,
            std::vector<View>* views, Eigen::MatrixXd* covariance) {
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  Se3LeftManifold manifold;
  std::unique_ptr<ceres::LossFunction> loss;
  if (options.huber_loss_px > 0.0) loss = std::make_unique<ceres::HuberLoss>(options.huber_loss_px);
  int num_corners = 0;
  // Every parameter block in one buffer, intrinsics first: ceres::Covariance orders its
  // columns by block address, so separate allocations made the covariance's last digits
  // depend on the heap's layout.
  const size_t p = camera->params.size();
  std::vector<double> storage(p + 7 * views->size());
  std::copy(camera->params.begin(), camera->params.end(), storage.begin());
  for (size_t k = 0; k < views->size(); ++k) {
    std::copy((*views)[k].pose.begin(), (*views)[k].pose.end(), storage.begin() + p + 7 * k);
  }
  double* params = storage.data();
  const auto pose_block = [&](size_t k) { return storage.data() + p + 7 * k; };
  VisitCameraModel(camera->model_id, [&](auto model) {
    using Model = decltype(model);
    for (size_t k = 0; k < views->size(); ++k) {
      const View& view = (*views)[k];
      for (const CornerObservation& c : view.observation->corners) {
        problem.AddResidualBlock(
            BoardReprojectionError<Model>::Create(c.pixel, c.point_in_board, 1.0), loss.get(),
            params, pose_block(k));
        ++num_corners;
      }
      problem.SetManifold(pose_block(k), &manifold);
    }
    return 0;
  });
  SetCameraModelBounds(&problem, camera->model_id, params);
  ceres::Solver::Options solver_options;
  // One non-eliminated block (the intrinsics): the reduced system is tiny and dense. Eigen's
  // dense Cholesky on it gives the same bits run after run (SuiteSparse's, through BLAS
  // kernels that depend on memory alignment, did not).
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.dense_linear_algebra_library_type = ceres::EIGEN;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.num_threads = 1;
  // An explicit elimination ordering (poses, then intrinsics): Ceres's own depends on where
  // the blocks happen to lie in memory, which made the last digits differ from run to run.
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (size_t k = 0; k < views->size(); ++k) ordering->AddElementToGroup(pose_block(k), 0);
  ordering->AddElementToGroup(params, 1);
  solver_options.linear_solver_ordering = ordering;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  std::copy(storage.begin(), storage.begin() + p, camera->params.begin());
  for (size_t k = 0; k < views->size(); ++k) {
    std::copy(pose_block(k), pose_block(k) + 7, (*views)[k].pose.begin());
  }
  if (!summary.IsSolutionUsable() || !(camera->params[0] > 0.0) || !(camera->params[1] > 0.0)) {
    return false;
  }
  if (!with_covariance) return true;
  covariance->resize(0, 0);
  // Covariance of the intrinsics alone, marginal over the views' poses: the Schur complement
  // of the pose blocks in J^T J, accumulated view by view from the sparse Jacobian (linear in
  // the views; a dense SVD of the whole Jacobian is cubic in them).
  ceres::Problem::EvaluateOptions eval_options;
  eval_options.parameter_blocks.push_back(params);
  for (size_t k = 0; k < views->size(); ++k) eval_options.parameter_blocks.push_back(pose_block(k));
  eval_options.num_threads = 1;
  ceres::CRSMatrix jacobian;
  if (!problem.Evaluate(eval_options, nullptr, nullptr, nullptr, &jacobian)) return true;
  Eigen::MatrixXd c;
  if (!internal::MarginalCovarianceOfFirstBlock(jacobian, static_cast<int>(p), 6, &c)) {
    return true;  // singular: no covariance
  }
  // Ceres' covariance is for unit-variance residuals: scale by the measured variance.
  const int dof = std::max(1, 2 * num_corners - static_cast<int>(p) -
                                  6 * static_cast<int>(views->size()));
  const double sigma2 = 2.0 * summary.final_cost / dof;
  *covariance = sigma2 * c;
  return true;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

void IntrinsicsCalibrationOptions::Check() const {
  auto fail = [](const char* name, double value, const char* constraint) {
    std::ostringstream s;
    s << value << " must be " << constraint;
    throw InputError("", std::string("IntrinsicsCalibrationOptions.") + name, s.str());
  };
  if (!(huber_loss_px >= 0.0) || !std::isfinite(huber_loss_px)) {
    fail("huber_loss_px", huber_loss_px, "finite and >= 0");
  }
  if (!(outlier_rms_factor > 1.0)) fail("outlier_rms_factor", outlier_rms_factor, "> 1");
  if (!(outlier_min_rms_px > 0.0)) fail("outlier_min_rms_px", outlier_min_rms_px, "> 0");
  if (max_rejection_rounds < 0) fail("max_rejection_rounds", max_rejection_rounds, ">= 0");
  if (min_corners_per_frame < 4) fail("min_corners_per_frame", min_corners_per_frame, ">= 4");
  if (min_frames < 2) fail("min_frames", min_frames, ">= 2");
  if (max_iterations < 1) fail("max_iterations", max_iterations, ">= 1");
  pose_options.Check();
}

Eigen::VectorXd IntrinsicsCalibrationResult::StdDev() const {
  if (covariance.size() == 0) return Eigen::VectorXd();
  return covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
}

std::string IntrinsicsCalibrationResult::BriefReport() const {
  std::ostringstream s;
  s << CameraModelName(camera.model_id) << " " << camera.width << "x" << camera.height << ": "
    << (success ? "calibrated" : "FAILED") << (message.empty() ? "" : " (" + message + ")")
    << "\n";
  if (success) {
    const Eigen::VectorXd sd = StdDev();
    std::istringstream names(CameraModelParamsInfo(camera.model_id));
    for (size_t i = 0; i < camera.params.size(); ++i) {
      std::string name;
      std::getline(names >> std::ws, name, ',');
      s << "  " << name << " = " << camera.params[i];
      if (sd.size() > 0) s << " +- " << sd(static_cast<int>(i));
      s << "\n";
    }
    s << "  reprojection RMS " << rms_px << " px over " << num_corners_used << " corners in "
      << num_frames_used << " frames\n";
  }
  for (const RejectedFrame& r : rejected) {
    s << "  rejected frame " << r.frame_id << " board " << r.board_id << ": " << r.reason << "\n";
  }
  return s.str();
}

// One calibration; wide-angle models start from InitialWideCamera's `preset`.
IntrinsicsCalibrationResult CalibrateIntrinsicsFrom(CameraModelId model_id,
                                                    const CameraObservations& observations,
                                                    const IntrinsicsCalibrationOptions& options,
                                                    int preset) {
  try {
    options.Check();
  } catch (const InputError& e) {
    RIGCAL_CHECK(false) << e.what();
  }
  RIGCAL_CHECK(observations.width > 0 && observations.height > 0)
      << "image size of " << observations.camera_name << " unknown";
  IntrinsicsCalibrationResult result;
  std::vector<View> views;
  for (const FrameObservations& frame : observations.frames) {
    for (const BoardObservation& board : frame.result.boards) {
      View view;
      view.frame_id = frame.frame_id;
      view.observation = &board;
      if (board.NumCorners() < options.min_corners_per_frame) {
        Reject(view, std::to_string(board.NumCorners()) + " corners < min_corners_per_frame",
               &result);
      } else {
        views.push_back(view);
      }
    }
  }
  auto fail = [&](const std::string& why) {
    result.success = false;
    result.message = why;
    return result;
  };
  if (static_cast<int>(views.size()) < options.min_frames) {
    return fail(std::to_string(views.size()) + " usable frames, fewer than min_frames");
  }
  Camera camera;
  const std::optional<Camera>& start = options.initial_camera;
  if (start && start->model_id == model_id && start->width == observations.width &&
      start->height == observations.height &&
      static_cast<int>(start->params.size()) == CameraModelNumParams(model_id)) {
    camera = *start;
  } else if (!CameraModelIsPinhole(model_id)) {
    if (!InitialWideCamera(model_id, observations.width, observations.height, views, preset,
                           &camera)) {
      return fail("initialisation failed: no focal length from 0.1 to 3 image widths fits "
                  "the views");
    }
  } else if (!InitialCamera(model_id, observations.width, observations.height, views, &camera) &&
             !InitialCamera(model_id, observations.width, observations.height, BestViews(views),
                            &camera)) {
    return fail("closed-form initialisation (initCameraMatrix2D) failed");
  }
  result.initial_camera = camera;
  // Initial poses and the facing test.
  std::vector<View> kept;
  std::map<int, int> sign_sum;
  for (View& view : views) {
    Rigid3 T;
    if (!internal::PlanarPnp(camera, view.observation->corners, &T)) {
      Reject(view, "planar PnP failed", &result);
      continue;
    }
    view.pose = PackRigid3(T);
    sign_sum[view.observation->board_id] += internal::BoardNormalSign(T);
    kept.push_back(view);
  }
  views.clear();
  for (View& view : kept) {
    const int sum = sign_sum[view.observation->board_id];
    const int sign = internal::BoardNormalSign(UnpackRigid3(view.pose.data()));
    if (options.reject_flipped && sum != 0 && sign != (sum > 0 ? 1 : -1)) {
      Reject(view, "board seen from the back compared with the other frames (mirrored corner "
                   "order, e.g. a flipped checkerboard)", &result);
    } else {
      views.push_back(view);
    }
  }
  for (int round = 0;; ++round) {
    if (static_cast<int>(views.size()) < options.min_frames) {
      return fail(std::to_string(views.size()) + " frames left, fewer than min_frames");
    }
    if (!Adjust(options, false, &camera, &views, nullptr)) return fail("bundle adjustment failed");
    UpdateRms(camera, &views);
    if (round >= options.max_rejection_rounds) break;
    std::vector<double> rms;
    for (const View& view : views) rms.push_back(view.rms_px);
    const double median = Median(rms);
    const double threshold = std::max(options.outlier_min_rms_px, options.outlier_rms_factor * median);
    std::vector<View> inliers;
    for (const View& view : views) {
      if (view.rms_px > threshold) {
        std::ostringstream why;
        why << "reprojection RMS " << view.rms_px << " px > " << threshold << " px (max of "
            << options.outlier_min_rms_px << " px and " << options.outlier_rms_factor
            << " x median " << median << " px)";
        Reject(view, why.str(), &result);
      } else {
        inliers.push_back(view);
      }
    }
    if (inliers.size() == views.size()) break;
    views.swap(inliers);
  }
  if (options.compute_covariance) Adjust(options, true, &camera, &views, &result.covariance);
  UpdateRms(camera, &views);
  double sum_squares = 0.0;
  for (const View& view : views) {
    sum_squares += view.rms_px * view.rms_px * view.observation->NumCorners();
    result.num_corners_used += view.observation->NumCorners();
  }
  result.num_frames_used = static_cast<int>(views.size());
  result.rms_px = std::sqrt(sum_squares / result.num_corners_used);
  result.camera = camera;
  for (const View& view : views) {
    const Rigid3 initial = UnpackRigid3(view.pose.data());
    BoardPose pose = EstimateBoardPose(camera, *view.observation, options.pose_options, &initial);
    pose.frame_id = view.frame_id;
    result.poses.push_back(std::move(pose));
  }
  result.success = true;
  std::ostringstream summary;
  summary << result.num_frames_used << " frames, RMS " << result.rms_px << " px, "
          << result.rejected.size() << " rejected";
  result.message = summary.str();
  return result;
}

IntrinsicsCalibrationResult CalibrateIntrinsics(CameraModelId model_id,
                                                const CameraObservations& observations,
                                                const IntrinsicsCalibrationOptions& options) {
  const bool warm = options.initial_camera && options.initial_camera->model_id == model_id;
  if (CameraModelIsPinhole(model_id) || warm) {
    return CalibrateIntrinsicsFrom(model_id, observations, options, 0);
  }
  // Wide-angle models: every start, the fit with the lowest RMS over (nearly) the most
  // corners kept.
  std::vector<IntrinsicsCalibrationResult> results;
  int most = 0;
  for (int preset = 0; preset < kWideModelStarts; ++preset) {
    results.push_back(CalibrateIntrinsicsFrom(model_id, observations, options, preset));
    if (results.back().success) most = std::max(most, results.back().num_corners_used);
  }
  int best = 0;
  for (int k = 1; k < kWideModelStarts; ++k) {
    const IntrinsicsCalibrationResult& r = results[k];
    if (!r.success || r.num_corners_used < 0.98 * most) continue;
    const IntrinsicsCalibrationResult& b = results[best];
    if (!b.success || b.num_corners_used < 0.98 * most || r.rms_px < b.rms_px) best = k;
  }
  return results[best];
}

}  // namespace rigcal
