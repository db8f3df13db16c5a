#include "rigcal/simulation/opencv_hand_eye.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "rigcal/geometry/rotation.h"

namespace rigcal {
namespace {

cv::Mat CvRotation(const Rigid3& T) {
  cv::Mat m(3, 3, CV_64F);
  const Eigen::Matrix3d r = T.RotationMatrix();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m.at<double>(i, j) = r(i, j);
  }
  return m;
}

cv::Mat CvTranslation(const Rigid3& T) {
  cv::Mat m(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) m.at<double>(i) = T.translation(i);
  return m;
}

bool FromCv(const cv::Mat& r, const cv::Mat& t, Rigid3* out) {
  if (r.rows != 3 || r.cols != 3 || t.total() != 3) return false;
  cv::Mat rd, td;
  r.convertTo(rd, CV_64F);
  t.convertTo(td, CV_64F);
  Eigen::Matrix3d rot;
  Eigen::Vector3d tr;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rot(i, j) = rd.at<double>(i, j);
    tr(i) = td.at<double>(i);
  }
  if (!rot.allFinite() || !tr.allFinite()) return false;
  *out = Rigid3(ProjectToSO3(rot), tr);
  return true;
}

PeerSolver HandEyePeer(const std::string& name, cv::HandEyeCalibrationMethod method) {
  PeerSolver p;
  p.name = name;
  p.model = MlModel::kC;
  p.solve = [method](const std::vector<PosePair>&, const std::vector<MotionPair>& motions,
                     Rigid3* T_a_b) {
    std::vector<cv::Mat> rg{CvRotation(Rigid3())}, tg{CvTranslation(Rigid3())};
    std::vector<cv::Mat> rc{CvRotation(Rigid3())}, tc{CvTranslation(Rigid3())};
    for (const MotionPair& m : motions) {
      const Rigid3 b_inv = m.b.pose.Inverse();
      rg.push_back(CvRotation(m.a.pose));
      tg.push_back(CvTranslation(m.a.pose));
      rc.push_back(CvRotation(b_inv));
      tc.push_back(CvTranslation(b_inv));
    }
    cv::Mat r, t;
    cv::calibrateHandEye(rg, tg, rc, tc, r, t, method);
    return FromCv(r, t, T_a_b);
  };
  return p;
}

PeerSolver RobotWorldPeer(const std::string& name, cv::RobotWorldHandEyeCalibrationMethod method) {
  PeerSolver p;
  p.name = name;
  p.model = MlModel::kB;
  p.solve = [method](const std::vector<PosePair>& pairs, const std::vector<MotionPair>&,
                     Rigid3* T_a_b) {
    std::vector<cv::Mat> rw, tw, rb, tb;
    for (const PosePair& pair : pairs) {
      const Rigid3 b_v = pair.b.pose.Inverse(), a_w = pair.a.pose.Inverse();
      rw.push_back(CvRotation(b_v));
      tw.push_back(CvTranslation(b_v));
      rb.push_back(CvRotation(a_w));
      tb.push_back(CvTranslation(a_w));
    }
    cv::Mat r_bw, t_bw, r_gc, t_gc;
    cv::calibrateRobotWorldHandEye(rw, tw, rb, tb, r_bw, t_bw, r_gc, t_gc, method);
    Rigid3 b_a;
    if (!FromCv(r_gc, t_gc, &b_a)) return false;
    *T_a_b = b_a.Inverse();
    return true;
  };
  return p;
}

}  // namespace

std::vector<PeerSolver> OpenCvHandEyePeers() {
  return {HandEyePeer("opencv_tsai", cv::CALIB_HAND_EYE_TSAI),
          HandEyePeer("opencv_park", cv::CALIB_HAND_EYE_PARK),
          HandEyePeer("opencv_horaud", cv::CALIB_HAND_EYE_HORAUD),
          HandEyePeer("opencv_andreff", cv::CALIB_HAND_EYE_ANDREFF),
          HandEyePeer("opencv_daniilidis", cv::CALIB_HAND_EYE_DANIILIDIS),
          RobotWorldPeer("opencv_shah", cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH),
          RobotWorldPeer("opencv_li", cv::CALIB_ROBOT_WORLD_HAND_EYE_LI)};
}

std::string OpenCvVersion() { return CV_VERSION; }

}  // namespace rigcal
