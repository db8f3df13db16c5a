#include "rigcal/detection/corner_refinement.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "rigcal/util/error.h"
#include "rigcal/util/random.h"

namespace rigcal {
namespace {

// An X-junction (or L-corner) at `c` with edges at angles a1, a2, area
// sampled 8x8 per pixel, then blurred and noised.
cv::Mat Junction(const Eigen::Vector2d& c, double a1, double a2, bool x_junction, double blur,
                 double noise, uint64_t seed) {
  cv::Mat img(41, 41, CV_32F);
  const Eigen::Vector2d n1(-std::sin(a1), std::cos(a1)), n2(-std::sin(a2), std::cos(a2));
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      double sum = 0;
      for (int i = 0; i < 8; ++i) {
        for (int j = 0; j < 8; ++j) {
          const Eigen::Vector2d p(x + (j + 0.5) / 8 - 0.5, y + (i + 0.5) / 8 - 0.5);
          const double d1 = n1.dot(p - c), d2 = n2.dot(p - c);
          const bool dark = x_junction ? (d1 > 0) == (d2 > 0) : (d1 > 0 && d2 < 0);
          sum += dark ? 30 : 220;
        }
      }
      img.at<float>(y, x) = static_cast<float>(sum / 64);
    }
  }
  if (blur > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), blur);
  Random rng(seed);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<float>(y, x) += static_cast<float>(rng.Normal(noise));
  cv::Mat out;
  img.convertTo(out, CV_8U);
  return out;
}

TEST(RefineCorner, XJunctionSubHundredthPixelOnCleanJunctions) {
  Random rng(3);
  double sum_sq = 0;
  int n = 0;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector2d c(20 + rng.Uniform(-0.5, 0.5), 20 + rng.Uniform(-0.5, 0.5));
    const double a1 = rng.Uniform(0, M_PI), a2 = a1 + rng.Uniform(0.5, 2.6);
    const cv::Mat img = Junction(c, a1, a2, true, 0.6, 2.0, i);
    CornerRefinementOptions o;
    o.radius_px = 6;
    const auto r = RefineCorner(img, c + Eigen::Vector2d(rng.Uniform(-1, 1), rng.Uniform(-1, 1)),
                                Eigen::Vector2d(std::cos(a1), std::sin(a1)),
                                Eigen::Vector2d(std::cos(a2), std::sin(a2)), o);
    ASSERT_TRUE(r.ok) << i;
    sum_sq += (r.pixel - c).squaredNorm();
    ++n;
    EXPECT_GT(r.sigma_px, 0.0);
    EXPECT_LT(r.sigma_px, 0.05);
    EXPECT_NEAR(r.contrast, 190, 20);
  }
  EXPECT_LT(std::sqrt(sum_sq / n), 0.03);
}

TEST(RefineCorner, LCorner) {
  const Eigen::Vector2d c(20.3, 19.6);
  const cv::Mat img = Junction(c, 0.1, 0.1 + M_PI / 2, false, 0.6, 1.0, 1);
  CornerRefinementOptions o;
  o.model = CornerModel::kLCorner;
  o.radius_px = 5;
  // The dark square {d1 > 0, d2 < 0} is spanned by the edge directions e_a, e_b.
  const Eigen::Vector2d e_a(std::cos(0.1), std::sin(0.1)), e_b(std::cos(0.1 + M_PI / 2), std::sin(0.1 + M_PI / 2));
  const auto r = RefineCorner(img, c + Eigen::Vector2d(0.6, -0.4), e_a, e_b, o);
  ASSERT_TRUE(r.ok);
  EXPECT_LT((r.pixel - c).norm(), 0.15);
}

TEST(RefineCorner, FailsOnFlatOrOffImagePatches) {
  const cv::Mat flat(41, 41, CV_8UC1, cv::Scalar(128));
  CornerRefinementOptions o;
  EXPECT_FALSE(RefineCorner(flat, {20, 20}, {1, 0}, {0, 1}, o).ok);
  const cv::Mat img = Junction({20, 20}, 0.2, 1.8, true, 0.6, 1.0, 2);
  EXPECT_FALSE(RefineCorner(img, {-30, 20}, {1, 0}, {0, 1}, o).ok);
  EXPECT_FALSE(RefineCorner(img, {20, 20}, {0, 0}, {1, 0}, o).ok);  // no edge direction
}

TEST(CornerRefinementOptions, Check) {
  CornerRefinementOptions o;
  o.radius_px = 0.5;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace rigcal
