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

// Polygon-disc intersection areas against closed forms: a square holding the disc, a
// half plane through the centre, and a square inside the disc; and a footprint on a
// circle grid's disc edge against numeric integration.
TEST(CoverageTest, PolygonDiscAreaClosedForms) {
  const double r = 0.3;
  const Eigen::Vector2d c(0.1, -0.2);
  const std::array<Eigen::Vector2d, 4> big = {Eigen::Vector2d(-1, -1), {1, -1}, {1, 1}, {-1, 1}};
  EXPECT_NEAR(PolygonDiscArea(big.data(), 4, c, r), M_PI * r * r, 1e-14);
  const std::array<Eigen::Vector2d, 4> half = {Eigen::Vector2d(0.1, -1), {1, -1}, {1, 1}, {0.1, 1}};
  EXPECT_NEAR(PolygonDiscArea(half.data(), 4, c, r), 0.5 * M_PI * r * r, 1e-14);
  const std::array<Eigen::Vector2d, 4> small = {Eigen::Vector2d(0.05, -0.25), {0.15, -0.25},
                                                 {0.15, -0.15}, {0.05, -0.15}};
  EXPECT_NEAR(PolygonDiscArea(small.data(), 4, c, r), 0.01, 1e-15);
  // A circular segment: the strip x >= c.x + d cuts r^2 acos(d/r) - d sqrt(r^2 - d^2).
  const double d = 0.17;
  const std::array<Eigen::Vector2d, 4> cut = {Eigen::Vector2d(c.x() + d, -1), {1, -1}, {1, 1},
                                               {c.x() + d, 1}};
  EXPECT_NEAR(PolygonDiscArea(cut.data(), 4, c, r),
              r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d), 1e-14);
  // Clockwise polygons give the negative area.
  const std::array<Eigen::Vector2d, 4> cw = {big[3], big[2], big[1], big[0]};
  EXPECT_NEAR(PolygonDiscArea(cw.data(), 4, c, r), -M_PI * r * r, 1e-14);
}

TEST(CoverageTest, FootprintOnADiscEdgeMatchesNumericIntegration) {
  CircleGridParams p;
  p.rows = 2;
  p.cols = 2;
  p.spacing = 0.03;
  p.diameter = 0.012;
  const BoardTexture texture = MakeBoardTexture(MakeCircleGrid(p), {});
  // A rotated footprint across the edge of the disc at (0, 0).
  const std::array<Eigen::Vector2d, 4> quad = {Eigen::Vector2d(0.0050, -0.0008), {0.0066, -0.0004},
                                                {0.0062, 0.0012}, {0.0046, 0.0008}};
  const FootprintIntegral f = IntegrateFootprint(texture, quad, false);
  // Numeric: point samples on a fine grid inside the quad.
  const int n = 800;
  double sum = 0.0;
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double a = (i + 0.5) / n, b = (j + 0.5) / n;
      const Eigen::Vector2d q = quad[0] + a * (quad[1] - quad[0]) + b * (quad[3] - quad[0]);
      sum += texture.AlbedoAt(q.x(), q.y());
      ++inside;
    }
  }
  EXPECT_NEAR(f.MeanAlbedo(), sum / inside, 2e-3);
  EXPECT_GT(f.MeanAlbedo(), texture.discs[0].albedo + 0.1);
  EXPECT_LT(f.MeanAlbedo(), texture.disc_background - 0.1);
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
