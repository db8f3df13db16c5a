#include "rigcal/render/coverage.h"

#include <cmath>

#include <gtest/gtest.h>

namespace rigcal {
namespace {

// A 3x2 grid of cells with distinct albedos over [0, 3] x [0, 2].
BoardTexture TestTexture() {
  BoardTexture t;
  t.x_breaks = {0.0, 1.0, 2.0, 3.0};
  t.y_breaks = {0.0, 1.0, 2.0};
  t.albedo = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f};
  t.back_albedo = 0.9f;
  return t;
}

std::array<Eigen::Vector2d, 4> Square(const Eigen::Vector2d& c, double half, double angle) {
  std::array<Eigen::Vector2d, 4> q;
  const Eigen::Rotation2Dd r(angle);
  const Eigen::Vector2d corners[4] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  for (int i = 0; i < 4; ++i) q[i] = c + r * corners[i];
  return q;
}

// Midpoint-rule integral of the albedo over the footprint (reference).
double NumericMeanAlbedo(const BoardTexture& t, const std::array<Eigen::Vector2d, 4>& q, int n) {
  double sum = 0.0, count = 0.0;
  const Eigen::Vector2d a = q[1] - q[0], b = q[3] - q[0];  // a parallelogram
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d p = q[0] + (i + 0.5) / n * a + (j + 0.5) / n * b;
      const float v = t.AlbedoAt(p.x(), p.y());
      if (v >= 0) sum += v, count += 1;
    }
  }
  return sum / count;
}

TEST(CoverageTest, InsideOneCell) {
  const BoardTexture t = TestTexture();
  const FootprintIntegral f = IntegrateFootprint(t, Square({1.5, 0.5}, 0.1, 0.3), false);
  EXPECT_NEAR(f.area, 0.04, 1e-15);
  EXPECT_DOUBLE_EQ(f.Coverage(), 1.0);
  EXPECT_NEAR(f.MeanAlbedo(), 0.2, 1e-7);
}

TEST(CoverageTest, StraddlingAnEdgeIsAreaWeighted) {
  const BoardTexture t = TestTexture();
  // 30% in the cell of 0.1, 70% in the cell of 0.2.
  const FootprintIntegral f = IntegrateFootprint(t, Square({1.2, 0.5}, 0.5, 0.0), false);
  EXPECT_NEAR(f.MeanAlbedo(), 0.3 * 0.1f + 0.7 * 0.2f, 1e-7);
}

TEST(CoverageTest, RotatedFootprintOverACornerMatchesNumericIntegration) {
  const BoardTexture t = TestTexture();
  for (double angle : {0.1, 0.7, 1.3}) {
    const auto q = Square({1.03, 0.98}, 0.21, angle);
    const FootprintIntegral f = IntegrateFootprint(t, q, false);
    EXPECT_NEAR(f.MeanAlbedo(), NumericMeanAlbedo(t, q, 2000), 2e-6) << angle;
    EXPECT_DOUBLE_EQ(f.Coverage(), 1.0);
  }
}

TEST(CoverageTest, PartlyOffTheSheetAndBackSide) {
  const BoardTexture t = TestTexture();
  const FootprintIntegral f = IntegrateFootprint(t, Square({3.0, 1.5}, 0.2, 0.0), false);
  EXPECT_NEAR(f.Coverage(), 0.5, 1e-12);
  EXPECT_NEAR(f.MeanAlbedo(), 0.6, 1e-7);
  const FootprintIntegral back = IntegrateFootprint(t, Square({1.0, 1.0}, 0.2, 0.4), true);
  EXPECT_NEAR(back.MeanAlbedo(), 0.9, 1e-7);
  const FootprintIntegral off = IntegrateFootprint(t, Square({5.0, 1.0}, 0.2, 0.0), false);
  EXPECT_EQ(off.Coverage(), 0.0);
}

}  // namespace
}  // namespace rigcal
