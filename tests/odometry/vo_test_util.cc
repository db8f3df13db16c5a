#include "vo_test_util.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "rigcal/geometry/rotation.h"

namespace rigcal::testing {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

MotionErrors EvaluateMotions(const VisualOdometryResult& result,
                             const std::vector<std::pair<std::string, std::string>>& frame_pairs,
                             const std::vector<Rigid3>& truth, VoCovarianceModel model) {
  MotionErrors e;
  VoMotionsOptions options;
  options.covariance = model;
  const CameraMotions motions = VisualOdometryMotions(result, frame_pairs, options);
  std::map<std::string, int> index;
  for (size_t i = 0; i < result.frame_ids.size(); ++i) index[result.frame_ids[i]] = static_cast<int>(i);
  const Rigid3& init_from = truth[index.at(result.stats.init_from)];
  const Rigid3& init_to = truth[index.at(result.stats.init_to)];
  const double gauge = 1.0 / (init_to.translation - init_from.translation).norm();
  std::vector<double> rotation, direction, relative;
  std::vector<Rigid3> estimated, actual;
  double nees = 0.0, nees_rotation = 0.0;
  int nees_count = 0;
  for (size_t k = 0; k < motions.motions.size(); ++k) {
    const auto& [from, to] = motions.frame_pairs[k];
    const Rigid3 m_true = truth[index.at(from)].Inverse() * truth[index.at(to)];
    const Rigid3& m = motions.motions[k].pose;
    rotation.push_back(RotationDistance(m, m_true) * 180.0 / M_PI);

    const Eigen::Vector3d a = m.translation.normalized(), b = m_true.translation.normalized();
    direction.push_back(std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI);
    estimated.push_back(m);
    actual.push_back(m_true);
    Rigid3 m_gauge = m_true;
    m_gauge.translation *= gauge;
    // The initialisation pair's baseline length is exact in the gauge (its
    // covariance is singular): no NEES for it.
    if (from == result.stats.init_from && to == result.stats.init_to) continue;
    const Vector6d error = LogSE3(m * m_gauge.Inverse());
    const Matrix6d& cov = motions.motions[k].cov;
    nees += error.dot(cov.ldlt().solve(error));
    const Eigen::Vector3d w = error.head<3>();
    nees_rotation += w.dot(cov.topLeftCorner<3, 3>().ldlt().solve(w));
    ++nees_count;
  }
  e.count = static_cast<int>(estimated.size());
  if (e.count == 0) return e;
  double num = 0.0, den = 0.0;
  for (int k = 0; k < e.count; ++k) {
    num += estimated[k].translation.dot(actual[k].translation);
    den += estimated[k].translation.squaredNorm();
  }
  e.ls_scale = num / den;
  double squares = 0.0;
  for (int k = 0; k < e.count; ++k) {
    const double error = (e.ls_scale * estimated[k].translation - actual[k].translation).norm();
    squares += error * error;
    relative.push_back(error / actual[k].translation.norm());
  }
  e.median_rotation_deg = Median(rotation);
  e.max_rotation_deg = *std::max_element(rotation.begin(), rotation.end());
  e.median_direction_deg = Median(direction);
  e.median_relative_translation = Median(relative);
  e.rms_translation_m = std::sqrt(squares / e.count);
  e.mean_nees = nees / std::max(nees_count, 1);
  e.mean_nees_rotation = nees_rotation / std::max(nees_count, 1);
  return e;
}

std::vector<std::pair<std::string, std::string>> FramePairs(const std::vector<std::string>& ids,
                                                            int step, int stride) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (size_t i = 0; i + step < ids.size(); i += stride) pairs.emplace_back(ids[i], ids[i + step]);
  return pairs;
}

std::string Describe(const MotionErrors& e) {
  std::ostringstream s;
  s << e.count << " motions: rotation error median " << e.median_rotation_deg << " deg (max "
    << e.max_rotation_deg << "), direction error median " << e.median_direction_deg
    << " deg, LS scale " << e.ls_scale << " m/VO, translation error median "
    << 100 * e.median_relative_translation << " % (RMS " << 1000 * e.rms_translation_m
    << " mm), NEES mean " << e.mean_nees << " (rotation part " << e.mean_nees_rotation << ")";
  return s.str();
}

}  // namespace rigcal::testing
