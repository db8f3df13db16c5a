#include "rig_test_util.h"

#include <cmath>

#include "pose_test_util.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/pose/board_pose.h"

namespace rigcal::testing {
namespace {

Camera EurocCam0() {
  return {CameraModelId::kPinholeRadtan, 752, 480,
          {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}};
}
Camera EurocCam1() {
  return {CameraModelId::kPinholeRadtan, 752, 480,
          {457.587, 456.134, 379.999, 255.238, -0.28368365, 0.07451284, -0.00010473, -3.555e-05}};
}

}  // namespace

SyntheticRig MakeStereoRig(int num_cameras, int num_frames, Random& rng, int tags) {
  SyntheticRig rig;
  AprilGridParams params;
  params.tag_rows = params.tag_cols = tags;
  rig.targets = TargetSet({MakeAprilGrid(params)});
  rig.cameras = {EurocCam0(), EurocCam1()};
  rig.T_cam_cam0 = {Rigid3::Identity(),
                    Rigid3(ExpSO3(Eigen::Vector3d(0.0141, 0.0004, -0.0023)),
                           Eigen::Vector3d(-0.110074, 0.000399, -0.000854))};
  if (num_cameras == 3) {
    Camera cam2 = EurocCam0();
    cam2.params[0] = 470.0;
    cam2.params[1] = 469.0;
    rig.cameras.push_back(cam2);
    rig.T_cam_cam0.push_back(Rigid3(ExpSO3(Eigen::Vector3d(5.0 * M_PI / 180.0, 0.01, 0.0)),
                                    Eigen::Vector3d(0.01, -0.10, 0.005)));
  }
  const Board& board = rig.targets.board(0);
  for (int f = 0; f < num_frames; ++f) {
    rig.T_cam0_board0.push_back(
        RandomVisibleView(rig.cameras[0], board, rng, tags * 1.0 / 6.0, 0.6, 40 * tags * tags / 36));
  }
  return rig;
}

SyntheticRig MakeNonOverlappingRig(int num_frames, Random& rng, int tags) {
  SyntheticRig rig;
  AprilGridParams p0;
  p0.tag_rows = p0.tag_cols = tags;
  p0.tag_size = 0.07 * 6 / tags;
  AprilGridParams p1 = p0;
  p1.tag_id_offset = tags * tags;
  rig.targets = TargetSet({MakeAprilGrid(p0, 0), MakeAprilGrid(p1, 1)});
  rig.cameras = {EurocCam0(), EurocCam1()};
  // cam1 = cam0 turned 180 degrees about y, its centre 5 cm right and 10 cm behind.
  const Rigid3 T_cam0_cam1(ExpSO3(Eigen::Vector3d(0.0, M_PI, 0.0)), Eigen::Vector3d(0.05, 0, -0.1));
  rig.T_cam_cam0 = {Rigid3::Identity(), T_cam0_cam1.Inverse()};
  // Nominal: each camera 1 m in front of its board's centre, looking at it squarely.
  const double half = 0.5 * rig.targets.board(0).Size().x();
  const Rigid3 nominal(Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal()),
                       Eigen::Vector3d(-half, half, 1.0));  // T_cam_board
  rig.T_ref_board1 = nominal.Inverse() * T_cam0_cam1 * nominal;
  for (int f = 0; f < num_frames; ++f) {
    const double roll = rng.Uniform(-M_PI, M_PI);
    const double azimuth = rng.Uniform(0.0, 2.0 * M_PI);
    const double tilt = rng.Uniform(0.1, 0.35);
    const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(tilt * std::cos(azimuth),
                                                     tilt * std::sin(azimuth), 0.0)) *
                              ExpSO3(Eigen::Vector3d(0, 0, roll));
    const Rigid3 delta(r, Eigen::Vector3d(rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05),
                                          rng.Uniform(-0.1, 0.1)));
    // T_board0_cam0 = nominal^-1 * delta.
    rig.T_cam0_board0.push_back((nominal.Inverse() * delta).Inverse());
  }
  return rig;
}

std::vector<CameraObservations> Observe(const SyntheticRig& rig, double sigma_px, Random& rng) {
  std::vector<CameraObservations> out(rig.cameras.size());
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    out[k].camera_name = "cam" + std::to_string(k);
    out[k].width = rig.cameras[k].width;
    out[k].height = rig.cameras[k].height;
    for (size_t f = 0; f < rig.T_cam0_board0.size(); ++f) {
      FrameObservations frame;
      frame.frame_id = std::to_string(f);
      for (int b = 0; b < rig.targets.NumBoards(); ++b) {
        const Rigid3 T_ref_board = b == 0 ? Rigid3::Identity() : rig.T_ref_board1;
        const Rigid3 T = rig.T_cam_cam0[k] * rig.T_cam0_board0[f] * T_ref_board;
        BoardObservation obs = ProjectBoard(rig.cameras[k], rig.targets.board(b), T, sigma_px, rng);
        // Only the front of a board is visible.
        const Eigen::Vector3d normal_in_cam = T.RotationMatrix().col(2);
        if (normal_in_cam.dot(T.translation) > 0.0) continue;
        if (obs.NumCorners() >= 8) frame.result.boards.push_back(obs);
      }
      if (!frame.result.boards.empty()) {
        frame.result.status = DetectionStatus::kOk;
        out[k].frames.push_back(frame);
      }
    }
  }
  return out;
}

Camera PerturbIntrinsics(const Camera& camera, double scale, Random& rng) {
  Camera c = camera;
  for (int i = 0; i < 4; ++i) c.params[i] *= 1.0 + rng.Uniform(-scale, scale);
  for (size_t i = 4; i < c.params.size(); ++i) c.params[i] += rng.Uniform(-0.1, 0.1) * scale;
  return c;
}

double Nees(const Rigid3& T_est, const Rigid3& T_true, const Matrix6d& cov) {
  const Vector6d e = LogSE3(T_est * T_true.Inverse());
  return e.dot(cov.ldlt().solve(e));
}

RigBundleAdjustmentResult AdjustRig(const std::vector<Camera>& cameras,
                                    const std::vector<CameraObservations>& observations,
                                    const TargetSet& targets, RigInitialGuess guess,
                                    const RigBundleAdjustmentOptions& options) {
  std::vector<CameraBoardPoses> poses;
  for (size_t k = 0; k < cameras.size() && k < observations.size(); ++k) {
    poses.push_back(EstimateBoardPoses(cameras[k], observations[k]));
  }
  guess.board_poses.clear();
  for (const CameraBoardPoses& p : poses) guess.board_poses.push_back(&p);
  return RunRigBundleAdjustment(cameras, observations, targets, guess, options);
}

}  // namespace rigcal::testing
