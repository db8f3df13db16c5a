#include "two_view.h"

#include <cmath>

#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>

#include "rigcal/geometry/rotation.h"
#include "vo_geometry.h"

namespace rigcal::vo {
namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr double kMaxRotationDisagreementDeg = 10.0;

// Rotation R minimising sum |b_i - R a_i|^2 over unit bearings (Procrustes).
Eigen::Matrix3d FitRotation(const std::vector<Eigen::Vector3d>& a,
                            const std::vector<Eigen::Vector3d>& b) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) m += b[i] * a[i].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

TwoViewMotion EstimateTwoViewMotion(const std::vector<Eigen::Vector2d>& from,
                                    const std::vector<Eigen::Vector2d>& to, double threshold,
                                    double focal) {
  TwoViewMotion motion;
  const size_t n = from.size();
  motion.inliers.assign(n, 0);
  if (n < 5 || to.size() != n) return motion;
  std::vector<cv::Point2d> cv_from, cv_to;
  for (size_t i = 0; i < n; ++i) {
    cv_from.emplace_back(from[i].x(), from[i].y());
    cv_to.emplace_back(to[i].x(), to[i].y());
  }
  cv::Mat mask, rotation, translation;
  try {
    const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
    const cv::Mat e = cv::findEssentialMat(cv_from, cv_to, identity, cv::RANSAC, 0.999, threshold,
                                           1000, mask);
    if (e.rows != 3 || e.cols != 3) return motion;
    // The essential matrix's inliers, for the pure-rotation fit.
    std::vector<Eigen::Vector3d> a, b;
    for (size_t i = 0; i < n; ++i) {
      if (mask.at<uchar>(static_cast<int>(i))) {
        a.push_back(from[i].homogeneous().normalized());
        b.push_back(to[i].homogeneous().normalized());
      }
    }
    if (a.size() < 3) return motion;
    const Eigen::Matrix3d r_rotation_only = FitRotation(a, b);
    std::vector<double> residuals;
    for (size_t i = 0; i < a.size(); ++i) residuals.push_back(Angle(r_rotation_only * a[i], b[i]));
    motion.rotation_residual_px = Median(residuals) * focal;

    if (cv::recoverPose(e, cv_from, cv_to, identity, rotation, translation, mask) <= 0) {
      return motion;
    }
    for (int i = 0; i < 3; ++i) {
      motion.translation[i] = translation.at<double>(i);
      for (int j = 0; j < 3; ++j) motion.rotation(i, j) = rotation.at<double>(i, j);
    }
  } catch (const cv::Exception&) {
    return motion;
  }
  std::vector<double> angles;
  for (size_t i = 0; i < n; ++i) {
    motion.inliers[i] = mask.at<uchar>(static_cast<int>(i)) != 0;
    if (!motion.inliers[i]) continue;
    ++motion.inlier_count;
    angles.push_back(Angle(motion.rotation * from[i].homogeneous().normalized(),
                           to[i].homogeneous().normalized()));
  }
  std::vector<Eigen::Vector3d> a, b;
  for (size_t i = 0; i < n; ++i) {
    if (!motion.inliers[i]) continue;
    a.push_back(from[i].homogeneous().normalized());
    b.push_back(to[i].homogeneous().normalized());
  }
  if (a.size() >= 3 &&
      RotationAngle(Eigen::Matrix3d(motion.rotation.transpose() * FitRotation(a, b))) <=
          kMaxRotationDisagreementDeg * kDegree) {
    motion.parallax_deg = Median(angles) / kDegree;
  }
  return motion;
}

}  // namespace rigcal::vo
