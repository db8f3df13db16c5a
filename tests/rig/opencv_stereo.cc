#include "opencv_stereo.h"

#include <chrono>
#include <map>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>


namespace rigcal::testing {
namespace {

const BoardObservation* FirstBoard(const FrameObservations& f) {
  return f.result.boards.empty() ? nullptr : &f.result.boards[0];
}

Camera FromOpenCv(const cv::Mat& k, const cv::Mat& d, int width, int height) {
  return {CameraModelId::kPinholeRadtan, width, height,
          {k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2), k.at<double>(1, 2),
           d.at<double>(0), d.at<double>(1), d.at<double>(2), d.at<double>(3)}};
}

cv::Mat CameraMatrix(const Camera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx(), 0, c.cx(), 0, c.fy(), c.cy(), 0, 0, 1);
}

}  // namespace

OpenCvStereoResult RunOpenCvStereo(const CameraObservations& obs0, const CameraObservations& obs1,
                                   int min_common_corners, bool fix_intrinsics, const Camera* cam0,
                                   const Camera* cam1) {
  OpenCvStereoResult out;
  std::map<std::string, const BoardObservation*> right;
  for (const FrameObservations& f : obs1.frames) {
    if (const BoardObservation* b = FirstBoard(f)) right[f.frame_id] = b;
  }
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> points0, points1;
  for (const FrameObservations& f : obs0.frames) {
    const BoardObservation* b0 = FirstBoard(f);
    auto it = right.find(f.frame_id);
    if (b0 == nullptr || it == right.end() || b0->board_id != it->second->board_id) continue;
    std::map<int, const CornerObservation*> corners1;
    for (const CornerObservation& c : it->second->corners) corners1[c.corner_id] = &c;
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> p0, p1;
    for (const CornerObservation& c0 : b0->corners) {
      auto c1 = corners1.find(c0.corner_id);
      if (c1 == corners1.end()) continue;
      o.emplace_back(c0.point_in_board.x(), c0.point_in_board.y(), c0.point_in_board.z());
      p0.emplace_back(c0.pixel.x(), c0.pixel.y());
      p1.emplace_back(c1->second->pixel.x(), c1->second->pixel.y());
    }
    if (static_cast<int>(o.size()) < min_common_corners) continue;
    object.push_back(o);
    points0.push_back(p0);
    points1.push_back(p1);
  }
  out.num_frames = static_cast<int>(object.size());
  if (out.num_frames < 3) return out;
  const cv::Size size0(obs0.width, obs0.height), size1(obs1.width, obs1.height);
  const auto start = std::chrono::steady_clock::now();
  cv::Mat k0, d0, k1, d1;
  std::vector<cv::Mat> rvecs, tvecs;
  int flags = cv::CALIB_FIX_K3;
  if (fix_intrinsics) {
    k0 = CameraMatrix(*cam0);
    k1 = CameraMatrix(*cam1);
    d0 = (cv::Mat_<double>(1, 5) << cam0->params[4], cam0->params[5], cam0->params[6],
          cam0->params[7], 0.0);
    d1 = (cv::Mat_<double>(1, 5) << cam1->params[4], cam1->params[5], cam1->params[6],
          cam1->params[7], 0.0);
    flags |= cv::CALIB_FIX_INTRINSIC;
  } else {
    cv::calibrateCamera(object, points0, size0, k0, d0, rvecs, tvecs, cv::CALIB_FIX_K3);
    cv::calibrateCamera(object, points1, size1, k1, d1, rvecs, tvecs, cv::CALIB_FIX_K3);
    flags |= cv::CALIB_USE_INTRINSIC_GUESS;
  }
  const auto stereo_start = std::chrono::steady_clock::now();
  cv::Mat R, T, E, F;
  out.rms_px = cv::stereoCalibrate(
      object, points0, points1, k0, d0, k1, d1, size0, R, T, E, F, flags,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10));
  const auto end = std::chrono::steady_clock::now();
  out.seconds = std::chrono::duration<double>(end - start).count();
  out.stereo_seconds = std::chrono::duration<double>(end - stereo_start).count();
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  cv::cv2eigen(R, r);
  cv::cv2eigen(T, t);
  out.T_cam1_cam0 = Rigid3(r, t);
  out.camera0 = FromOpenCv(k0, d0, obs0.width, obs0.height);
  out.camera1 = FromOpenCv(k1, d1, obs1.width, obs1.height);
  out.ok = true;
  return out;
}

}  // namespace rigcal::testing
