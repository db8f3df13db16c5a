// Renderer tests: ground-truth corners are the camera's projections, the
// rendered edges are unbiased (a saddle fit on clean renders recovers the
// corners to < 0.02 px RMS), the tag layout is the one apriltag detects, and
// the effects are deterministic.
#include "rigcal/render/renderer.h"

#include <cmath>
#include <map>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include "rigcal/geometry/rotation.h"
#include "rigcal/render/board_texture.h"

namespace rigcal {
namespace {

Camera EurocCamera() {
  return Camera{CameraModelId::kPinholeRadtan, 752, 480,
                {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359,
                 1.76187114e-05}};
}

Camera FisheyeCamera() {
  return Camera{CameraModelId::kPinholeEquidistant, 752, 480,
                {330.0, 329.5, 376.2, 240.7, -0.01, 0.003, -0.0005, 0.00003}};
}

Camera PinholeCamera() {
  return Camera{CameraModelId::kPinholeRadtan, 640, 480, {500.0, 500.0, 319.5, 239.5, 0, 0, 0, 0}};
}

// Board facing the camera (board z towards the camera), its centre at
// `center` (camera frame), tilted by `tilt` (rotation vector, board axes).
Rigid3 FacingPose(const Board& board, const Eigen::Vector3d& center, const Eigen::Vector3d& tilt) {
  const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(M_PI, 0, 0)) * ExpSO3(tilt);
  const Eigen::Vector2d size = board.Size();
  const Eigen::Vector3d mid(0.5 * size.x(), 0.5 * size.y(), 0.0);
  return Rigid3(R, center - R * mid);
}

Board TestAprilGrid() { return MakeAprilGrid(AprilGridParams{}); }  // 6x6, 0.088, 0.3
Board TestCheckerboard() {
  CheckerboardParams p;
  p.rows = 6;
  p.cols = 8;
  p.row_spacing = p.col_spacing = 0.04;
  return MakeCheckerboard(p);
}

// Saddle point of the Gaussian-smoothed image (sigma in pixels) near `start`:
// Newton on the gradient of G(c) = sum_p I_p g(p - c), evaluated exactly at
// the continuous position c. Returns false when it does not converge.
bool FitSaddle(const std::vector<double>& image, int width, int height, double sigma,
               Eigen::Vector2d start, Eigen::Vector2d* result) {
  Eigen::Vector2d c = start;
  // A fixed window around the start (re-centring it makes Newton cycle).
  const int radius = static_cast<int>(std::ceil(3.0 * sigma)) + 2;
  const int u0 = static_cast<int>(std::lround(c.x())), v0 = static_cast<int>(std::lround(c.y()));
  for (int iteration = 0; iteration < 30; ++iteration) {
    Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
    Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
    if (u0 - radius < 0 || v0 - radius < 0 || u0 + radius >= width || v0 + radius >= height) {
      return false;
    }
    for (int v = v0 - radius; v <= v0 + radius; ++v) {
      for (int u = u0 - radius; u <= u0 + radius; ++u) {
        const Eigen::Vector2d d = Eigen::Vector2d(u, v) - c;
        const double g = std::exp(-0.5 * d.squaredNorm() / (sigma * sigma));
        const double value = image[static_cast<size_t>(v) * width + u];
        gradient += value * g * d / (sigma * sigma);
        hessian += value * g * (d * d.transpose() / std::pow(sigma, 4) -
                                Eigen::Matrix2d::Identity() / (sigma * sigma));
      }
    }
    if (hessian.determinant() >= 0.0) return false;  // not a saddle
    const Eigen::Vector2d step = -hessian.inverse() * gradient;
    c += step;
    if ((c - start).norm() > 1.5) return false;
    if (step.norm() < 1e-6) {
      *result = c;
      return true;
    }
  }
  return false;
}

// Local scale check: the symmetric neighbourhood of the corner (half-size
// `symmetric_extent` metres along both board axes) spans >= `min_px` pixels.
bool LargeEnough(const Camera& camera, const Rigid3& T_cam_board, const Eigen::Vector3d& point,
                 double symmetric_extent, double min_px) {
  const Eigen::Vector2d p = camera.Project(T_cam_board * point);
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                     Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0)}) {
    Eigen::Vector2d q;
    if (!camera.Project(T_cam_board * (point + symmetric_extent * dir), &q)) return false;
    if ((q - p).norm() < min_px) return false;
  }
  return true;
}

struct SaddleStats {
  int count = 0;
  double sum_squared = 0.0;
  double max_error = 0.0;
  double Rms() const { return count ? std::sqrt(sum_squared / count) : 0.0; }
};

void MeasureSaddles(const Camera& camera, const Board& board, const BoardTexture& texture,
                    const std::vector<Rigid3>& poses, double symmetric_extent, bool quantise,
                    SaddleStats* stats) {
  const CameraRayMap rays(camera, 2);
  const BackgroundTexture background(5);
  // The fit samples the smoothed image on the pixel grid; its own error (the
  // aliasing of box-filtered edges, which depends on the corner's sub-pixel
  // phase) falls from ~0.04 px RMS at sigma 1.2 to ~0.006 px at sigma 3 on a
  // head-on board, with a mean near zero at every sigma.
  const double sigma = 2.5;
  for (const Rigid3& T_cam_board : poses) {
    const std::vector<BoardView> views = {{&board, &texture, T_cam_board}};
    std::vector<double> image = RenderRadiance(rays, views, Eigen::Matrix3d::Identity(), background);
    if (quantise) {
      const GrayImage gray = ApplyEffects(image, camera.width, camera.height, ImageEffects{}, 1);
      for (size_t i = 0; i < image.size(); ++i) image[i] = gray.pixels[i] / 255.0;
    }
    for (const CornerTruth& corner : VisibleCorners(camera, views, 4.0 * sigma + 2.0)) {
      if (!LargeEnough(camera, T_cam_board, board.CornerPoint(corner.corner_id), symmetric_extent,
                       3.0 * sigma + 1.0)) {
        continue;
      }
      const Eigen::Vector2d start = corner.pixel.array().round().matrix() + Eigen::Vector2d(0.3, -0.2);
      Eigen::Vector2d fit;
      ASSERT_TRUE(FitSaddle(image, camera.width, camera.height, sigma, start, &fit))
          << "corner " << corner.corner_id << " at " << corner.pixel.transpose();
      const double error = (fit - corner.pixel).norm();
      ++stats->count;
      stats->sum_squared += error * error;
      stats->max_error = std::max(stats->max_error, error);
    }
  }
}

std::vector<Rigid3> TestPoses(const Board& board, double distance) {
  std::vector<Rigid3> poses;
  const std::vector<Eigen::Vector3d> tilts = {
      {0.05, 0.03, 0.1}, {0.5, 0.1, 0.3}, {-0.2, 0.6, -0.4}, {0.35, -0.45, 0.9}, {-0.6, -0.2, 0.2}};
  for (size_t i = 0; i < tilts.size(); ++i) {
    poses.push_back(FacingPose(board, Eigen::Vector3d(0.02 * i, -0.01 * i, distance), tilts[i]));
  }
  return poses;
}

TEST(RendererTest, CheckerboardSaddlesAreUnbiased) {
  const Board board = TestCheckerboard();
  const BoardTexture texture = MakeBoardTexture(board, {});
  for (const Camera& camera : {EurocCamera(), FisheyeCamera()}) {
    SaddleStats stats;
    MeasureSaddles(camera, board, texture, TestPoses(board, 0.45), 0.02, false, &stats);
    std::printf("checkerboard, %s: %d corners, saddle RMS %.4f px, max %.4f px\n",
                CameraModelName(camera.model_id).c_str(), stats.count, stats.Rms(), stats.max_error);
    EXPECT_GT(stats.count, 150);
    EXPECT_LT(stats.Rms(), 0.02);
  }
}

TEST(RendererTest, KalibrAprilGridSaddlesAreUnbiased) {
  const Board board = TestAprilGrid();
  const BoardTexture texture = MakeBoardTexture(board, {});
  const double two_bits = 2.0 * board.aprilgrid().tag_size / 10.0;
  for (const Camera& camera : {EurocCamera(), FisheyeCamera()}) {
    SaddleStats stats;
    MeasureSaddles(camera, board, texture, TestPoses(board, 0.45), two_bits, false, &stats);
    std::printf("kalibr aprilgrid, %s: %d corners, saddle RMS %.4f px, max %.4f px\n",
                CameraModelName(camera.model_id).c_str(), stats.count, stats.Rms(), stats.max_error);
    EXPECT_GT(stats.count, 150);
    EXPECT_LT(stats.Rms(), 0.02);
  }
}

TEST(RendererTest, QuantisedRenderSaddlesStayUnbiased) {
  const Board board = TestCheckerboard();
  const BoardTexture texture = MakeBoardTexture(board, {});
  SaddleStats stats;
  MeasureSaddles(EurocCamera(), board, texture, TestPoses(board, 0.45), 0.02, true, &stats);
  std::printf("checkerboard, 8-bit: %d corners, saddle RMS %.4f px\n", stats.count, stats.Rms());
  EXPECT_LT(stats.Rms(), 0.02);
}

TEST(RendererTest, GroundTruthCornersAreProjections) {
  const Camera camera = EurocCamera();
  const Board board = TestAprilGrid();
  const BoardTexture texture = MakeBoardTexture(board, {});
  for (const Rigid3& T : TestPoses(board, 0.9)) {
    const std::vector<BoardView> views = {{&board, &texture, T}};
    const std::vector<CornerTruth> corners = VisibleCorners(camera, views);
    EXPECT_GT(corners.size(), 100u);
    for (const CornerTruth& corner : corners) {
      const Eigen::Vector2d expected = camera.Project(T * board.CornerPoint(corner.corner_id));
      EXPECT_EQ(corner.pixel, expected);
      EXPECT_TRUE(camera.IsInImage(corner.pixel));
    }
  }
}

TEST(RendererTest, VisibilityHandlesBackSideOcclusionAndImageEdge) {
  const Camera camera = EurocCamera();
  const Board board = TestCheckerboard();
  const BoardTexture texture = MakeBoardTexture(board, {});
  const Rigid3 front = FacingPose(board, Eigen::Vector3d(0, 0, 0.8), Eigen::Vector3d::Zero());
  // All 48 corners visible head-on.
  EXPECT_EQ(VisibleCorners(camera, {{&board, &texture, front}}).size(), 48u);
  // Seen from behind: none.
  const Rigid3 back = FacingPose(board, Eigen::Vector3d(0, 0, 0.8), Eigen::Vector3d(0, M_PI, 0));
  EXPECT_TRUE(VisibleCorners(camera, {{&board, &texture, back}}).empty());
  // A second board in front hides the first one entirely.
  const Board blocker = MakeCheckerboard(CheckerboardParams{6, 8, 0.06, 0.06}, 1);
  const BoardTexture blocker_texture = MakeBoardTexture(blocker, {});
  const Rigid3 near = FacingPose(blocker, Eigen::Vector3d(0, 0, 0.4), Eigen::Vector3d::Zero());
  const std::vector<CornerTruth> corners =
      VisibleCorners(camera, {{&board, &texture, front}, {&blocker, &blocker_texture, near}});
  for (const CornerTruth& c : corners) EXPECT_EQ(c.board_id, 1);
  EXPECT_EQ(corners.size(), 48u);
  // Half outside the image: only in-image corners are kept.
  const Rigid3 shifted = FacingPose(board, Eigen::Vector3d(0.75, 0, 0.8), Eigen::Vector3d::Zero());
  const std::vector<CornerTruth> partial = VisibleCorners(camera, {{&board, &texture, shifted}});
  EXPECT_GT(partial.size(), 0u);
  EXPECT_LT(partial.size(), 48u);
}

TEST(RendererTest, RenderedIntensitiesMatchTheTexture) {
  // Head-on, far from edges, a pixel shows the albedo of its cell; across an
  // edge the value is the area-weighted mix.
  const Camera camera = PinholeCamera();
  const Board board = TestCheckerboard();
  BoardTextureOptions options;
  const BoardTexture texture = MakeBoardTexture(board, options);
  const Rigid3 T(ExpSO3(Eigen::Vector3d(M_PI, 0, 0)), Eigen::Vector3d(-0.14, 0.1, 0.5));
  const CameraRayMap rays(camera);
  const std::vector<BoardView> views = {{&board, &texture, T}};
  const std::vector<double> image = RenderRadiance(rays, views, Eigen::Matrix3d::Identity(), BackgroundTexture(3));
  for (const CornerTruth& corner : VisibleCorners(camera, views)) {
    const Eigen::Vector3d p = board.CornerPoint(corner.corner_id);
    // Sample a pixel inside each of the four squares around the corner.
    for (int sx : {-1, 1}) {
      for (int sy : {-1, 1}) {
        const Eigen::Vector2d q = camera.Project(T * (p + Eigen::Vector3d(0.01 * sx, 0.01 * sy, 0)));
        const double value = image[static_cast<size_t>(std::lround(q.y())) * camera.width + std::lround(q.x())];
        EXPECT_DOUBLE_EQ(value, texture.AlbedoAt(p.x() + 0.01 * sx, p.y() + 0.01 * sy));
      }
    }
  }
}

TEST(RendererTest, StockAprilTagDetectsTheAprilTagFlavour) {
  const Camera camera = PinholeCamera();
  const Board board = TestAprilGrid();
  BoardTextureOptions options;
  options.flavour = BoardFlavour::kAprilTag;
  const BoardTexture texture = MakeBoardTexture(board, options);
  const Rigid3 T = FacingPose(board, Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(0.2, -0.15, 0.3));
  const std::vector<BoardView> views = {{&board, &texture, T}};
  const CameraRayMap rays(camera);
  const GrayImage gray = ApplyEffects(RenderRadiance(rays, views, Eigen::Matrix3d::Identity(), BackgroundTexture(9)),
                                      camera.width, camera.height, ImageEffects{}, 1);
  std::map<int, Eigen::Vector2d> truth;
  for (const CornerTruth& c : VisibleCorners(camera, views)) truth[c.corner_id] = c.pixel;

  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = 1.0;
  detector->nthreads = 1;
  image_u8_t im{gray.width, gray.height, gray.width, const_cast<uint8_t*>(gray.pixels.data())};
  zarray_t* detections = apriltag_detector_detect(detector, &im);
  int matched = 0;
  std::map<int, int> corner_index_to_k;  // apriltag p[i] -> rigcal corner k
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det;
    zarray_get(detections, i, &det);
    ASSERT_TRUE(board.HasTag(det->id)) << det->id;
    for (int j = 0; j < 4; ++j) {
      // apriltag 3 puts pixel centres at +0.5 (pixel (0,0) covers [0,1]^2).
      const Eigen::Vector2d p(det->p[j][0] - 0.5, det->p[j][1] - 0.5);
      int best_k = -1;
      double best = 1e9;
      for (int k = 0; k < 4; ++k) {
        if (!truth.count(4 * det->id + k)) continue;
        const double d = (truth.at(4 * det->id + k) - p).norm();
        if (d < best) best = d, best_k = k;
      }
      EXPECT_LT(best, 0.3) << "tag " << det->id << " corner " << j;
      if (corner_index_to_k.count(j)) {
        EXPECT_EQ(corner_index_to_k[j], best_k);
      }
      corner_index_to_k[j] = best_k;
    }
    ++matched;
  }
  EXPECT_EQ(matched, board.NumTags());
  std::printf("apriltag 3 p[0..3] = rigcal corners k = %d %d %d %d\n", corner_index_to_k[0],
              corner_index_to_k[1], corner_index_to_k[2], corner_index_to_k[3]);
  apriltag_detections_destroy(detections);
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
}

TEST(RendererTest, KalibrTagsReadAsTheirIdsThroughTheCornerHomography) {
  // Sample every bit of every tag via the homography of its true corners
  // (undistorted camera, so a homography is exact) and compare with the code.
  const Camera camera = PinholeCamera();
  const Board board = TestAprilGrid();
  const BoardTexture texture = MakeBoardTexture(board, {});
  const Rigid3 T = FacingPose(board, Eigen::Vector3d(0, 0, 1.1), Eigen::Vector3d(0.3, 0.2, 2.5));
  const std::vector<BoardView> views = {{&board, &texture, T}};
  const CameraRayMap rays(camera);
  const std::vector<double> image = RenderRadiance(rays, views, Eigen::Matrix3d::Identity(), BackgroundTexture(9));
  ASSERT_EQ(VisibleCorners(camera, views, 2.0).size(), 144u);  // the whole board in view
  for (int tag = board.FirstTagId(); tag <= board.LastTagId(); ++tag) {
    const std::array<int, 4> ids = board.TagCornerIds(tag);
    const Eigen::Vector3d p0 = board.CornerPoint(ids[0]), p2 = board.CornerPoint(ids[2]);
    const std::vector<bool> bits = Tag36h11Bits(tag);
    for (int row = 0; row < 6; ++row) {
      for (int col = 0; col < 6; ++col) {
        // Bit centre: 2-bit border, row 0 at the top (largest y).
        const double x = p0.x() + (2.5 + col) / 10.0 * (p2.x() - p0.x());
        const double y = p0.y() + (7.5 - row) / 10.0 * (p2.y() - p0.y());
        const Eigen::Vector2d q = camera.Project(T * Eigen::Vector3d(x, y, 0));
        const double value = image[static_cast<size_t>(std::lround(q.y())) * camera.width + std::lround(q.x())];
        EXPECT_EQ(value > 0.5, bits[row * 6 + col]) << "tag " << tag << " bit " << row << "," << col;
      }
    }
  }
}

TEST(RendererTest, EffectsAreDeterministicAndBehave) {
  std::vector<double> flat(64 * 48, 0.5);
  ImageEffects effects;
  effects.noise_sigma = 3.0;
  effects.blur_sigma = 1.0;
  effects.vignetting = 0.3;
  const GrayImage a = ApplyEffects(flat, 64, 48, effects, 42);
  const GrayImage b = ApplyEffects(flat, 64, 48, effects, 42);
  const GrayImage c = ApplyEffects(flat, 64, 48, effects, 43);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
  // Vignetting darkens the corners relative to the centre.
  effects.noise_sigma = 0.0;
  const GrayImage v = ApplyEffects(flat, 64, 48, effects, 1);
  EXPECT_LT(v.pixels[0] + 20, v.pixels[24 * 64 + 32]);
  // Exposure scales; values clip at 255.
  ImageEffects bright;
  bright.exposure = 3.0;
  EXPECT_EQ(ApplyEffects(flat, 64, 48, bright, 1).pixels[100], 255);
  EXPECT_THROW(ImageEffects{-1.0}.Check(), InputError);
}

TEST(RendererTest, BackgroundIsTexturedAndSeeded) {
  const BackgroundTexture background(7);
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double value = background.Radiance(Eigen::Vector3d(std::sin(0.01 * i), 0.1, 1.0).normalized());
    lo = std::min(lo, value);
    hi = std::max(hi, value);
  }
  EXPECT_GT(hi - lo, 0.1);
  const Eigen::Vector3d d = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  EXPECT_EQ(background.Radiance(d), BackgroundTexture(7).Radiance(d));
  EXPECT_NE(background.Radiance(d), BackgroundTexture(8).Radiance(d));
}

}  // namespace
}  // namespace rigcal
