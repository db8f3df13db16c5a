// End-to-end visual odometry on rendered image sequences of a textured room
// (textured_room.h): 100 frames, 752x480, consecutive frames 1-4 deg apart,
// frames 10-20 apart 20-60 deg apart, rotation about three axes, translation
// of +-6 to 12 cm, walls 1.4-4 m away, noise sigma 2 grey levels, blur 0.5 px;
// once through a pinhole camera and once through the EuRoC-like radtan camera.
// Measures the motions against ground truth: rotation error, translation
// direction, translation after one least-squares scale, and the NEES of the
// motion covariances in the VO gauge.
#include "rigcal/odometry/visual_odometry.h"

#include <cmath>
#include <iostream>
#include <map>
#include <memory>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/util/error.h"
#include "testing/test_util.h"
#include "textured_room.h"
#include "vo_test_util.h"

namespace rigcal {
namespace {

using testing::EvaluateMotions;
using testing::FramePairs;
using testing::MotionErrors;

struct Sequence {
  Camera camera;
  std::vector<Rigid3> truth;
  std::vector<std::string> ids, paths;
  VisualOdometryResult result;
};

// Renders and runs each sequence once per test binary.
const Sequence& GetSequence(bool distortion) {
  static std::unique_ptr<Sequence> cache[2];
  std::unique_ptr<Sequence>& sequence = cache[distortion ? 1 : 0];
  if (!sequence) {
    sequence = std::make_unique<Sequence>();
    sequence->camera = testing::EurocCamera(distortion);
    sequence->truth = testing::SmoothTrajectory(100);
    testing::WriteSequence(testing::MakeTestRoom(), sequence->camera, sequence->truth,
                           testing::MakeTempDir(distortion ? "odometry_radtan" : "odometry_pinhole"),
                           {}, distortion ? 2 : 1, &sequence->ids, &sequence->paths);
    sequence->result = RunMonocularOdometry(sequence->camera, sequence->ids, sequence->paths);
    const VisualOdometryResult& r = sequence->result;
    const VoTrackStats& s = r.stats;
    std::cout << (distortion ? "radtan" : "pinhole") << ": " << VoStatusName(r.status) << ": "
              << r.message << "\n  " << s.seconds << " s wall, " << s.cpu_seconds << " s CPU ("
              << 1000 * s.cpu_seconds / s.frames_total << " ms CPU per frame), tracked features median " << s.median_tracked_features << " min "
              << s.min_tracked_features << ", observations " << s.observations
              << ", pixel sigma " << s.pixel_sigma_px << " px, median depth "
              << s.median_point_depth << " VO, path " << s.path_length
              << " VO, end-to-end relative sigma " << s.end_to_end_relative_sigma << "\n";
  }
  return *sequence;
}

void ExpectAccurateAndHonest(bool distortion) {
  const Sequence& sequence = GetSequence(distortion);
  const VisualOdometryResult& result = sequence.result;
  ASSERT_EQ(result.status, VoStatus::kOk) << result.message;
  EXPECT_EQ(result.stats.frames_localised, 100);
  EXPECT_GE(result.stats.keyframes, 5);
  EXPECT_GE(result.stats.map_points, 800);
  EXPECT_GE(result.stats.min_tracked_features, 200);
  EXPECT_LT(result.stats.reprojection_rms_px, 0.15);
  // Per frame (the report's residual plot): every localised frame has an RMS, none far
  // above the overall one on this clean sequence, and their spread brackets it.
  ASSERT_EQ(result.reprojection_rms_px.size(), result.frame_ids.size());
  double lo = 1e9, hi = 0.0;
  for (size_t f = 0; f < result.frame_ids.size(); ++f) {
    if (!result.localised[f]) {
      EXPECT_EQ(result.reprojection_rms_px[f], -1.0);
      continue;
    }
    lo = std::min(lo, result.reprojection_rms_px[f]);
    hi = std::max(hi, result.reprojection_rms_px[f]);
  }
  EXPECT_GT(lo, 0.0);
  EXPECT_LE(lo, result.stats.reprojection_rms_px);
  EXPECT_GE(hi, result.stats.reprojection_rms_px);
  EXPECT_LT(hi, 3.0 * result.stats.reprojection_rms_px);

  // Consecutive frames, and frames 10, 15, 20 apart (every 5th start).
  for (int step : {1, 10, 15, 20}) {
    const auto pairs = FramePairs(sequence.ids, step, step == 1 ? 1 : 5);
    const MotionErrors e = EvaluateMotions(result, pairs, sequence.truth);
    const MotionErrors independent = EvaluateMotions(result, pairs, sequence.truth,
                                                     VoCovarianceModel::kIndependent);
    std::cout << (distortion ? "radtan" : "pinhole") << " step " << step << ": "
              << testing::Describe(e) << "; independent-noise NEES " << independent.mean_nees
              << "\n";
    ASSERT_EQ(e.count, static_cast<int>(pairs.size()));
    // Brief: <= 0.1 deg median; measured ~0.003 deg, so 0.02 catches regressions.
    EXPECT_LT(e.median_rotation_deg, 0.02);
    EXPECT_LT(e.max_rotation_deg, 0.05);
    if (step == 1) {
      EXPECT_LT(e.median_direction_deg, 2.0);  // ~1 mm baselines
    } else {
      EXPECT_LT(e.median_direction_deg, 0.3);
      EXPECT_LT(e.median_relative_translation, 0.01);
    }
    EXPECT_LT(e.rms_translation_m, 1e-3);
    // NEES of 6-dof motions against the truth in the VO gauge: ~6 when honest.
    // Averages over 16-99 motions, which share frames and are correlated.
    EXPECT_GT(e.mean_nees, 2.5);
    EXPECT_LT(e.mean_nees, 12.0);
  }
}

TEST(VisualOdometry, PinholeRoomMotionsAreAccurateAndHonest) { ExpectAccurateAndHonest(false); }
TEST(VisualOdometry, RadtanRoomMotionsAreAccurateAndHonest) { ExpectAccurateAndHonest(true); }

TEST(VisualOdometry, InitialBaselineIsTheVoUnit) {
  const Sequence& sequence = GetSequence(true);
  const VisualOdometryResult& result = sequence.result;
  ASSERT_TRUE(result.IsUsable());
  std::map<std::string, int> index;
  for (size_t i = 0; i < result.frame_ids.size(); ++i) index[result.frame_ids[i]] = i;
  const int from = index.at(result.stats.init_from), to = index.at(result.stats.init_to);
  EXPECT_LT(result.T_world_cam[from].translation.norm(), 1e-12);
  EXPECT_LT(RotationAngle(result.T_world_cam[from]), 1e-12);
  EXPECT_NEAR((result.T_world_cam[to].translation - result.T_world_cam[from].translation).norm(),
              1.0, 1e-9);
  // The gauge fixes that baseline's length exactly: its motion's translation
  // norm has (numerically) zero variance, unless a scale prior is added.
  const CameraMotions exact = VisualOdometryMotions(result, {{result.stats.init_from,
                                                              result.stats.init_to}});
  ASSERT_EQ(exact.motions.size(), 1u);
  const double sigma_norm = SigmaTranslationNorm(exact.motions[0].pose, exact.motions[0].cov);
  const double sigma_trace = std::sqrt(TranslationCovariance(exact.motions[0].pose,
                                                             exact.motions[0].cov).trace());
  EXPECT_LT(sigma_norm, 1e-6 * sigma_trace);
  VoMotionsOptions prior;
  prior.scale_sigma = 0.5;
  const CameraMotions with_prior = VisualOdometryMotions(
      result, {{result.stats.init_from, result.stats.init_to}}, prior);
  EXPECT_NEAR(SigmaTranslationNorm(with_prior.motions[0].pose, with_prior.motions[0].cov), 0.5,
              1e-6);
}

TEST(VisualOdometry, MotionsForCallerChosenPairs) {
  const Sequence& sequence = GetSequence(false);
  const VisualOdometryResult& result = sequence.result;
  ASSERT_TRUE(result.IsUsable());
  // A board camera's pairs: a chain with a long hop, plus pairs that name
  // frames this camera does not have.
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"0000", "0012"}, {"0012", "0030"}, {"0030", "0031"}, {"0031", "0047"},
      {"0047", "9999"}, {"0050", "0050"}, {"0047", "0065"}};
  std::vector<std::pair<std::string, std::string>> skipped;
  VoMotionsOptions options;
  options.scale_sigma = 1.0;
  const CameraMotions motions = VisualOdometryMotions(result, pairs, options, &skipped);
  ASSERT_EQ(motions.motions.size(), 5u);
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_EQ(skipped[0].second, "9999");
  EXPECT_EQ(skipped[1].first, "0050");
  EXPECT_EQ(motions.frame_pairs.back().second, "0065");
  ASSERT_EQ(motions.joint_cov.rows(), 30);
  // A chain (no cycle) with a scale prior: positive definite, and the
  // diagonal blocks are the motions' own covariances.
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(motions.joint_cov).info(), Eigen::Success);
  for (int k = 0; k < 5; ++k) {
    EXPECT_LT((motions.joint_cov.block<6, 6>(6 * k, 6 * k) - motions.motions[k].cov).norm(),
              1e-15 * motions.motions[k].cov.norm() + 1e-300);
  }
  // Motions compose like the poses: M(0,12) M(12,30) = M(0,30).
  const CameraMotions long_hop = VisualOdometryMotions(result, {{"0000", "0030"}});
  const Rigid3 composed = motions.motions[0].pose * motions.motions[1].pose;
  EXPECT_LT(RotationDistance(composed, long_hop.motions[0].pose), 1e-12);
  EXPECT_LT(TranslationDistance(composed, long_hop.motions[0].pose), 1e-12);
}

}  // namespace
}  // namespace rigcal

namespace rigcal {
namespace {

// Not run by default (about 10 s per sequence): NEES over several noise
// seeds and trajectory phases, for both cameras. Run with
//   odometry_visual_odometry_test --gtest_also_run_disabled_tests --gtest_filter=*NeesOverSeeds
TEST(VisualOdometry, DISABLED_NeesOverSeeds) {
  const testing::TexturedRoom room = testing::MakeTestRoom();
  for (bool distortion : {false, true}) {
    const Camera camera = testing::EurocCamera(distortion);
    std::vector<double> nees[2], nees_independent[2];
    for (int seed = 0; seed < 4; ++seed) {
      // Shift the trajectory's phase by taking a later window of a longer one.
      std::vector<Rigid3> truth = testing::SmoothTrajectory(100 + 13 * seed);
      truth.erase(truth.begin(), truth.begin() + 13 * seed);
      std::vector<std::string> ids, paths;
      testing::WriteSequence(room, camera, truth, testing::MakeTempDir("odometry_seeds"), {},
                             100 + seed, &ids, &paths);
      const VisualOdometryResult result = RunMonocularOdometry(camera, ids, paths);
      ASSERT_EQ(result.status, VoStatus::kOk) << result.message;
      for (int group = 0; group < 2; ++group) {
        const auto pairs = group == 0 ? FramePairs(ids, 1, 1) : FramePairs(ids, 15, 5);
        nees[group].push_back(EvaluateMotions(result, pairs, truth).mean_nees);
        nees_independent[group].push_back(
            EvaluateMotions(result, pairs, truth, VoCovarianceModel::kIndependent).mean_nees);
      }
      std::cout << (distortion ? "radtan" : "pinhole") << " seed " << seed << ": NEES step 1 "
                << nees[0].back() << " (independent " << nees_independent[0].back()
                << "), step 15 " << nees[1].back() << " (independent "
                << nees_independent[1].back() << ")\n";
    }
  }
}

}  // namespace
}  // namespace rigcal
