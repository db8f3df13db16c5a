// Benchmark (not a test): rigcal's rig bundle adjustment (pixel-level Model A, intrinsics free
// or fixed) against cv::stereoCalibrate (OpenCV 4.6) on the same detections, side by side:
// solve time, reprojection RMS (both: sqrt of the mean squared corner error over both
// cameras), baseline |t| and, where a reference exists, the error against it.
//
//   synthetic  EuRoC-like stereo, 20 views of an AprilGrid, Gaussian noise 0.3 px, truth known;
//              intrinsics free (both start from their own per-camera calibration)
//   sourishg   ../shared/data/sourishg_stereo_9x6: 29 real webcam pairs, rigcal's
//              CheckerboardDetector; intrinsics free
//   euroc      ../shared/data/euroc_cam_april: 30 real AprilGrid detection pairs, Kalibr's
//              reference intrinsics fixed (OpenCV: CALIB_FIX_INTRINSIC); reference T from Kalibr
//
// Times: "adjust" is the joint adjustment alone (rigcal RunRigBundleAdjustment; OpenCV
// stereoCalibrate), "total" includes the per-camera intrinsics and the initial extrinsics.
// Usage: build-rig/bench_rig [--trials N]   (synthetic repetitions, default 5)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "opencv_stereo.h"
#include "pose_test_util.h"
#include "rig_test_util.h"
#include "rigcal/detection/board_detector.h"
#include "rigcal/io/dataset.h"
#include "rigcal/pose/intrinsics_calibration.h"
#include "rigcal/rig/rig_bundle_adjustment.h"
#include "rigcal/pose/rig_initialization.h"

namespace rigcal {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Row {
  double adjust_ms = 0, total_ms = 0, rms = 0, baseline = 0, trans_err_mm = -1, rot_err_deg = -1;
  int frames = 0;
};

void Print(const char* data, const char* method, const Row& r) {
  std::printf("| %-10s | %-22s | %6d | %9.1f | %9.1f | %7.4f | %9.5f |", data, method, r.frames,
              r.adjust_ms, r.total_ms, r.rms, r.baseline);
  if (r.trans_err_mm >= 0) {
    std::printf(" %8.3f | %8.4f |\n", r.trans_err_mm, r.rot_err_deg);
  } else {
    std::printf("      -   |      -   |\n");
  }
}

void Compare(const char* name, const std::vector<CameraObservations>& obs, const TargetSet& targets,
             const std::vector<Camera>* fixed, const Rigid3* T_cam1_cam0_ref) {
  Row ours, cv;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Camera> cameras;
  if (fixed != nullptr) {
    cameras = *fixed;
  } else {
    for (const CameraObservations& o : obs) {
      cameras.push_back(CalibrateIntrinsics(CameraModelId::kPinholeRadtan, o).camera);
    }
  }
  const RigInitialization init = InitializeRigExtrinsics(cameras, obs, targets);
  RigBundleAdjustmentOptions options;
  if (fixed == nullptr) options.refine_intrinsics = {true};
  const auto t1 = std::chrono::steady_clock::now();
  const RigBundleAdjustmentResult r = RunRigBundleAdjustment(cameras, obs, targets, init.guess,
                                                             options);
  ours.adjust_ms = 1e3 * Seconds(t1);
  ours.total_ms = 1e3 * Seconds(t0);
  ours.rms = r.rms_px;
  ours.frames = r.num_frames_used;
  const Rigid3 T_ours = r.cameras[1].T_cam_cam0;
  ours.baseline = T_ours.translation.norm();

  const testing::OpenCvStereoResult o = testing::RunOpenCvStereo(
      obs[0], obs[1], 8, fixed != nullptr, fixed ? &(*fixed)[0] : nullptr,
      fixed ? &(*fixed)[1] : nullptr);
  cv.adjust_ms = 1e3 * o.stereo_seconds;
  cv.total_ms = 1e3 * o.seconds;
  cv.rms = o.rms_px;
  cv.frames = o.num_frames;
  cv.baseline = o.T_cam1_cam0.translation.norm();
  if (T_cam1_cam0_ref != nullptr) {
    ours.trans_err_mm = 1e3 * TranslationDistance(T_ours, *T_cam1_cam0_ref);
    ours.rot_err_deg = kRadToDeg * RotationDistance(T_ours, *T_cam1_cam0_ref);
    cv.trans_err_mm = 1e3 * TranslationDistance(o.T_cam1_cam0, *T_cam1_cam0_ref);
    cv.rot_err_deg = kRadToDeg * RotationDistance(o.T_cam1_cam0, *T_cam1_cam0_ref);
  }
  Print(name, "rigcal rig BA", ours);
  Print(name, "cv::stereoCalibrate", cv);
  const double sigma_b = r.Pair(0, 1).sigma_xi_norm;
  std::printf("|            | rigcal sigma(|t|) %.3f mm, %d corners rejected, chi2/dof %.2f |\n",
              1e3 * sigma_b, r.num_corners_rejected, r.chi2_per_dof);
}

std::vector<CameraObservations> Detect(const std::string& dir, const TargetSet& targets) {
  const Dataset dataset = DiscoverDataset(dir);
  BoardDetector detector(targets, DetectorOptions());
  std::vector<CameraObservations> out(dataset.NumCameras());
  for (int c = 0; c < dataset.NumCameras(); ++c) {
    out[c].camera_name = dataset.cameras[c].name;
    for (const DatasetFrame& frame : dataset.frames) {
      if (!frame.HasImage(c)) continue;
      FrameObservations f;
      f.frame_id = frame.id;
      cv::Mat gray;
      f.result = detector.DetectFile(frame.image_paths[c], 0, 0, &gray);
      out[c].width = gray.cols;
      out[c].height = gray.rows;
      if (!f.result.boards.empty()) out[c].frames.push_back(f);
    }
  }
  return out;
}

}  // namespace
}  // namespace rigcal

int main(int argc, char** argv) {
  using namespace rigcal;
  int trials = 5;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--trials") == 0) trials = std::atoi(argv[i + 1]);
  }
  std::printf("| data       | method                 | frames | adjust ms |  total ms | RMS px  | "
              "baseline m | dt mm    | dR deg   |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  Random rng(2024);
  for (int t = 0; t < trials; ++t) {
    const testing::SyntheticRig rig = testing::MakeStereoRig(2, 20, rng);
    const std::vector<CameraObservations> obs = testing::Observe(rig, 0.3, rng);
    Compare(("synth" + std::to_string(t)).c_str(), obs, rig.targets, nullptr, &rig.T_cam_cam0[1]);
  }
  const std::string data = testing::SharedDataDir();
  if (!data.empty() && std::filesystem::exists(data + "/sourishg_stereo_9x6")) {
    CheckerboardParams params;
    params.cols = 9;
    params.rows = 6;
    params.row_spacing = params.col_spacing = 0.02423;
    const TargetSet targets({MakeCheckerboard(params)});
    Compare("sourishg", Detect(data + "/sourishg_stereo_9x6", targets), targets, nullptr, nullptr);
  }
  if (!data.empty() && std::filesystem::exists(data + "/euroc_cam_april")) {
    const std::string dir = data + "/euroc_cam_april";
    const std::vector<CameraObservations> obs = {
        testing::ReadEurocAprilCsvFolder(dir + "/cam0", "cam0", 752, 480),
        testing::ReadEurocAprilCsvFolder(dir + "/cam1", "cam1", 752, 480)};
    const std::vector<Camera> cameras = {
        {CameraModelId::kPinholeRadtan, 752, 480,
         {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}},
        {CameraModelId::kPinholeRadtan, 752, 480,
         {457.587, 456.134, 379.999, 255.238, -0.28368365, 0.07451284, -0.00010473, -3.555e-05}}};
    Eigen::Matrix3d r;
    r << 0.999997256478, -0.002317135723, -0.000343393121, 0.002312067192, 0.999898048507,
        -0.014090668453, 0.000376008102, 0.014089835847, 0.999900662638;
    const Rigid3 kalibr_T_cam1_cam0 =
        Rigid3(r, Eigen::Vector3d(0.110074137800, -0.000156612054, 0.000889382785)).Inverse();
    const TargetSet targets({MakeAprilGrid(AprilGridParams())});
    Compare("euroc", obs, targets, &cameras, &kalibr_T_cam1_cam0);
    // Variants of the rigcal options on EuRoC (the data's early cam1 frames fit poorly).
    const RigInitialization init = InitializeRigExtrinsics(cameras, obs, targets);
    for (int variant = 0; variant < 5; ++variant) {
      RigBundleAdjustmentOptions options;
      if (variant == 3) options.view_outlier_min_rms_px = 100.0;
      if (variant == 4) options.outlier_probability = 1e-9;
      if (variant == 1 || variant == 2) options.reject_outliers = false;
      if (variant == 2) options.huber_loss_px = 0.0;
      const RigBundleAdjustmentResult res = RunRigBundleAdjustment(cameras, obs, targets,
                                                                   init.guess, options);
      const Rigid3& T = res.cameras[1].T_cam_cam0;
      std::printf("| euroc      | %-22s | %6d |           |           | %7.4f | %9.5f | %8.3f | %8.4f |\n",
                  variant == 0   ? "rigcal default"
                  : variant == 1 ? "rigcal no rejection"
                  : variant == 2 ? "rigcal no rej., no Huber"
                  : variant == 3 ? "rigcal corner rej. only"
                                 : "rigcal p = 1e-9",
                  res.num_frames_used, res.rms_px, T.translation.norm(),
                  1e3 * TranslationDistance(T, kalibr_T_cam1_cam0),
                  kRadToDeg * RotationDistance(T, kalibr_T_cam1_cam0));
    }
  }
  return 0;
}
