// The front end alone (private header src/odometry/feature_tracker.h): KLT +
// anchored template alignment on rendered images, against the ground-truth
// projections of the wall points the tracks started on.
#include "feature_tracker.h"

#include <algorithm>
#include <iostream>
#include <map>

#include <gtest/gtest.h>

#include "textured_room.h"

namespace rigcal {
namespace {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}

TEST(FeatureTracker, TracksFollowTheWallPointsWithoutDrift) {
  const testing::TexturedRoom room = testing::MakeTestRoom();
  const std::vector<Rigid3> truth = testing::SmoothTrajectory(60);
  for (bool distortion : {false, true}) {
    const Camera camera = testing::EurocCamera(distortion);
    const VisualOdometryOptions options;
    vo::FeatureTracker tracker(camera, options);
    std::map<int, Eigen::Vector3d> start;  // track id -> wall point
    std::map<int, int> first_frame;
    std::map<int, std::vector<double>> errors_by_age;
    std::vector<double> frame_mean_error;  // |mean error vector| per frame
    int fewest_tracked = 1 << 30;
    for (int f = 0; f < static_cast<int>(truth.size()); ++f) {
      const cv::Mat image = room.Render(camera, truth[f], {}, 100 + f);
      int tracked = 0;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      int count = 0;
      for (const vo::TrackedFeature& feature : tracker.Process(f, image, &tracked)) {
        if (!start.count(feature.id)) {
          Eigen::Vector3d ray;
          ASSERT_TRUE(camera.Unproject(feature.pixel, &ray));
          start[feature.id] = room.Intersect(truth[f], ray);
          first_frame[feature.id] = f;
          continue;
        }
        const Eigen::Vector2d error =
            feature.pixel - camera.Project(truth[f].Inverse() * start[feature.id]);
        errors_by_age[std::min(f - first_frame[feature.id], 40)].push_back(error.norm());
        sum += error;
        ++count;
      }
      if (f > 0) fewest_tracked = std::min(fewest_tracked, tracked);
      if (count > 0) frame_mean_error.push_back((sum / count).norm());
    }
    const char* name = distortion ? "radtan" : "pinhole";
    std::vector<double> young, old;  // ages 1-5 and 20-40+
    for (auto& [age, errors] : errors_by_age) {
      if (age <= 5) young.insert(young.end(), errors.begin(), errors.end());
      if (age >= 20) old.insert(old.end(), errors.begin(), errors.end());
    }
    std::cout << name << ": tracked per frame >= " << fewest_tracked << "; error vs truth, ages 1-5: median "
              << Percentile(young, 0.5) << " p90 " << Percentile(young, 0.9) << " px; ages 20-40+: median "
              << Percentile(old, 0.5) << " p90 " << Percentile(old, 0.9)
              << " px; per-frame mean error vector: median " << Percentile(frame_mean_error, 0.5)
              << " px\n";
    EXPECT_GE(fewest_tracked, 250);
    EXPECT_LT(Percentile(young, 0.5), 0.08);
    EXPECT_LT(Percentile(young, 0.9), 0.25);
    // Anchored templates: no growth with the track's age (frame-to-frame KLT
    // drifts ~0.1 px per frame here).
    EXPECT_LT(Percentile(old, 0.5), Percentile(young, 0.5) + 0.02);
    EXPECT_LT(Percentile(frame_mean_error, 0.5), 0.01);
  }
}

TEST(FeatureTracker, FindsNothingOnAFlatNoisyImage) {
  const Camera camera = testing::EurocCamera(false);
  VisualOdometryOptions options;
  vo::FeatureTracker tracker(camera, options);
  cv::Mat flat(camera.height, camera.width, CV_8U, cv::Scalar(128));
  cv::Mat noise(camera.height, camera.width, CV_8S);
  cv::randn(noise, 0, 2);
  cv::add(flat, noise, flat, cv::noArray(), CV_8U);
  int tracked = 0;
  EXPECT_EQ(tracker.Process(0, flat, &tracked).size(), 0u);
}

// AlignPatch on one rendered frame pair against the true correspondence: the
// rotation warp removes the viewpoint-dependent part of the plain affine's bias.
TEST(AlignPatch, RotationWarpRemovesTheViewpointBias) {
  const Camera camera = testing::EurocCamera(false);
  const testing::TexturedRoom room = testing::MakeTestRoom();
  const std::vector<Rigid3> truth = testing::SmoothTrajectory(11);
  testing::RenderOptions render;
  render.noise_sigma = 0.0;
  const int window = 21, r = window / 2;
  const cv::Mat a = room.Render(camera, truth[0], render, 1);
  const cv::Mat b = room.Render(camera, truth[10], render, 2);
  const vo::FloatImage fa(a), fb(b);
  auto a_to_b = [&](const Eigen::Vector2d& pixel) {
    Eigen::Vector3d ray;
    camera.Unproject(pixel, &ray);
    return camera.Project(truth[10].Inverse() * room.Intersect(truth[0], ray));
  };
  const Eigen::Matrix3d b_from_a = (truth[10].Inverse() * truth[0]).RotationMatrix();
  std::vector<double> self, affine, warped;
  for (int y = 40; y < 440; y += 20) {
    for (int x = 40; x < 712; x += 20) {
      const Eigen::Vector2d p(x, y), q = a_to_b(p);
      if (!(q.x() > 30 && q.y() > 30 && q.x() < 720 && q.y() < 450)) continue;
      vo::FeatureTracker::Patch patch;
      std::vector<Eigen::Vector2d> offsets;
      Eigen::Vector3d ray_centre;
      camera.Unproject(p, &ray_centre);
      const Eigen::Vector2d centre_b = camera.Project(b_from_a * ray_centre);
      for (int oy = -r; oy <= r; ++oy) {
        for (int ox = -r; ox <= r; ++ox) {
          patch.values.push_back(fa.value.at<float>(y + oy, x + ox));
          Eigen::Vector3d ray;
          camera.Unproject(p + Eigen::Vector2d(ox, oy), &ray);
          offsets.push_back(camera.Project(b_from_a * ray) - centre_b);
        }
      }
      double rms = 0.0;
      vo::FeatureTracker::Patch copy = patch;
      Eigen::Vector2d c = p + Eigen::Vector2d(0.3, -0.2);
      if (vo::AlignPatch(fa, window, nullptr, &copy, &c, &rms)) self.push_back((c - p).norm());
      copy = patch;
      c = q + Eigen::Vector2d(0.3, -0.2);
      if (vo::AlignPatch(fb, window, nullptr, &copy, &c, &rms)) affine.push_back((c - q).norm());
      copy = patch;
      c = q + Eigen::Vector2d(0.3, -0.2);
      if (vo::AlignPatch(fb, window, &offsets, &copy, &c, &rms)) warped.push_back((c - q).norm());
    }
  }
  std::cout << "10 frames (~25 deg) apart, noise-free: median error affine " << Percentile(affine, 0.5)
            << " px, rotation warp " << Percentile(warped, 0.5) << " px (" << warped.size()
            << " patches); self-alignment " << Percentile(self, 0.5) << " px\n";
  ASSERT_GT(warped.size(), 200u);
  EXPECT_LT(Percentile(self, 0.99), 1e-3);
  EXPECT_LT(Percentile(warped, 0.5), 0.03);
  EXPECT_LT(Percentile(warped, 0.5), 0.8 * Percentile(affine, 0.5));
}

}  // namespace
}  // namespace rigcal
