// Scene planes: the texture is seeded, multi-scale and not periodic; rendered
// planes sit where the camera projects them (edge positions to ~1e-3 px),
// show their texture on both sides, and the nearest surface wins; on the
// shipped VO set (test_images/nonoverlap_board_and_scene) a KLT front end
// finds features all over cam1's image and tracks them where the ground truth
// (poses, planes) says they go.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "rigcal/geometry/rotation.h"
#include "rigcal/render/plane_texture.h"
#include "rigcal/render/renderer.h"
#include "rigcal/render/scene.h"

namespace rigcal {
namespace {
namespace fs = std::filesystem;

Camera PinholeCamera() {
  return Camera{CameraModelId::kPinholeRadtan, 640, 480, {500.0, 500.0, 319.5, 239.5, 0, 0, 0, 0}};
}

float Cell(const BoardTexture& t, int i, int j) {
  return t.albedo[static_cast<size_t>(j) * t.NumCellsX() + i];
}

TEST(PlaneTextureTest, SeededMultiScaleHighContrastAndNotPeriodic) {
  PlaneTextureOptions options;
  options.seed = 5;
  options.cell_size = 0.02;
  options.levels = 4;
  const BoardTexture a = MakePlaneTexture(3.0, 2.0, options);
  ASSERT_EQ(a.NumCellsX(), 150);
  ASSERT_EQ(a.NumCellsY(), 100);
  EXPECT_EQ(a.x_breaks.back(), 3.0);
  EXPECT_EQ(a.albedo, MakePlaneTexture(3.0, 2.0, options).albedo);
  // The texture of a smaller plane is the corner of the larger one's.
  const BoardTexture small = MakePlaneTexture(1.01, 0.5, options);
  ASSERT_EQ(small.NumCellsX(), 51);
  for (int j = 0; j < small.NumCellsY(); ++j) {
    for (int i = 0; i < small.NumCellsX(); ++i) ASSERT_EQ(Cell(small, i, j), Cell(a, i, j));
  }
  options.seed = 6;
  const BoardTexture b = MakePlaneTexture(3.0, 2.0, options);
  int same = 0;
  for (size_t i = 0; i < a.albedo.size(); ++i) same += a.albedo[i] == b.albedo[i];
  EXPECT_LT(same, static_cast<int>(a.albedo.size()) / 10);
  // Contrast: albedos in [0.04, 0.96], a third of them darker than 0.2 or
  // brighter than 0.8; neighbouring cells differ by > 0.2 in a quarter of the pairs.
  int extreme = 0, edges = 0, pairs = 0;
  for (int j = 0; j < a.NumCellsY(); ++j) {
    for (int i = 0; i < a.NumCellsX(); ++i) {
      const float v = Cell(a, i, j);
      ASSERT_GE(v, 0.04f - 1e-6f);
      ASSERT_LE(v, 0.96f + 1e-6f);
      extreme += v < 0.2f || v > 0.8f;
      if (i + 1 < a.NumCellsX()) {
        edges += std::abs(v - Cell(a, i + 1, j)) > 0.2f;
        ++pairs;
      }
    }
  }
  std::printf("plane texture: %.2f extreme cells, %.2f strong edges\n",
              static_cast<double>(extreme) / a.albedo.size(), static_cast<double>(edges) / pairs);
  EXPECT_GT(extreme, static_cast<int>(a.albedo.size()) / 3);
  EXPECT_GT(edges, pairs / 4);
  // Multi-scale: runs of equal cells along rows have every length 1..8 (the
  // block sizes) and none longer than a top-level block.
  std::vector<int> runs(20, 0);
  for (int j = 0; j < a.NumCellsY(); ++j) {
    int run = 1;
    for (int i = 1; i <= a.NumCellsX(); ++i) {
      if (i < a.NumCellsX() && Cell(a, i, j) == Cell(a, i - 1, j)) {
        ++run;
      } else {
        ++runs[std::min(run, 19)];
        run = 1;
      }
    }
  }
  for (int length : {1, 2, 4, 8}) EXPECT_GT(runs[length], 50) << "runs of " << length;
  for (int length = 9; length < 20; ++length) EXPECT_EQ(runs[length], 0) << "runs of " << length;
  // Not periodic: the normalised autocorrelation at any shift of 1..40 cells
  // along x or y stays small.
  double mean = 0.0;
  for (float v : a.albedo) mean += v;
  mean /= a.albedo.size();
  double variance = 0.0;
  for (float v : a.albedo) variance += (v - mean) * (v - mean);
  variance /= a.albedo.size();
  double worst = 0.0;
  for (int shift = 9; shift <= 40; ++shift) {  // beyond the largest block
    for (int axis = 0; axis < 2; ++axis) {
      double sum = 0.0;
      int n = 0;
      for (int j = 0; j + (axis ? shift : 0) < a.NumCellsY(); ++j) {
        for (int i = 0; i + (axis ? 0 : shift) < a.NumCellsX(); ++i) {
          sum += (Cell(a, i, j) - mean) *
                 (Cell(a, i + (axis ? 0 : shift), j + (axis ? shift : 0)) - mean);
          ++n;
        }
      }
      worst = std::max(worst, std::abs(sum / n / variance));
    }
  }
  std::printf("plane texture: largest autocorrelation at shifts 9..40 cells %.3f\n", worst);
  EXPECT_LT(worst, 0.1);
}

TEST(PlaneTextureTest, ChecksItsOptions) {
  PlaneTextureOptions options;
  options.cell_size = 0.0;
  EXPECT_THROW(MakePlaneTexture(1, 1, options), InputError);
  options = PlaneTextureOptions();
  options.levels = 11;
  EXPECT_THROW(MakePlaneTexture(1, 1, options), InputError);
  options = PlaneTextureOptions();
  EXPECT_THROW(MakePlaneTexture(0.0, 1, options), InputError);
  options.cell_size = 1e-4;
  try {
    MakePlaneTexture(100, 100, options);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "cell_size");
  }
}

// A plane textured black for x < edge and white beyond, seen obliquely by an
// undistorted pinhole camera: in every image row, the white share of the row
// (the box-filtered coverage) puts the edge where the camera projects it.
TEST(PlaneRenderTest, EdgeIsWhereTheCameraProjectsIt) {
  const Camera camera = PinholeCamera();
  const CameraRayMap rays(camera);
  const double edge = 0.0123;
  BoardTexture texture;
  texture.x_breaks = {-20.0, edge, 20.0};
  texture.y_breaks = {-20.0, 20.0};
  texture.albedo = {0.1f, 0.9f};
  int rows = 0;
  double worst = 0.0;
  for (const Eigen::Vector3d& tilt :
       {Eigen::Vector3d(0.3, -0.4, 0.2), Eigen::Vector3d(-0.6, 0.2, 1.1),
        Eigen::Vector3d(0.1, 0.7, -0.5)}) {
    for (double side : {1.0, -1.0}) {  // seen from the front and from behind
      const Rigid3 T_cam_plane(ExpSO3(Eigen::Vector3d(side > 0 ? 0.0 : M_PI, 0, 0)) * ExpSO3(tilt),
                               Eigen::Vector3d(0.05, -0.03, 2.0));
      const std::vector<double> image = RenderRadiance(
          rays, {}, {{&texture, T_cam_plane}}, Eigen::Matrix3d::Identity(), BackgroundTexture(1));
      const Eigen::Vector2d p0 = camera.Project(T_cam_plane * Eigen::Vector3d(edge, -1, 0));
      const Eigen::Vector2d p1 = camera.Project(T_cam_plane * Eigen::Vector3d(edge, 1, 0));
      const Eigen::Vector2d white = camera.Project(T_cam_plane * Eigen::Vector3d(edge + 0.3, 0, 0));
      auto line_x = [&](double v) {
        return p0.x() + (p1.x() - p0.x()) * (v - p0.y()) / (p1.y() - p0.y());
      };
      const bool white_right = white.x() > line_x(white.y());
      for (int v = 0; v < camera.height; ++v) {
        const double expected = line_x(v);
        if (!(expected > 10 && expected < camera.width - 10)) continue;
        double share = 0.0;
        bool covered = true;  // the plane fills the row (every pixel corner hits it)
        for (int u = 0; u <= camera.width; ++u) {
          for (int dv = 0; dv <= 1; ++dv) {
            Eigen::Vector3d ray;
            covered = covered && rays.CornerRay(u, v + dv, &ray) &&
                      std::isfinite(SurfaceRange({}, {{&texture, T_cam_plane}}, ray));
          }
          if (u < camera.width)
            share += (image[static_cast<size_t>(v) * camera.width + u] - 0.1) / 0.8;
        }
        if (!covered) continue;
        const double measured = white_right ? camera.width - 0.5 - share : share - 0.5;
        worst = std::max(worst, std::abs(measured - expected));
        ++rows;
      }
    }
  }
  std::printf("plane edge: %d rows, worst position error %.5f px\n", rows, worst);
  EXPECT_GT(rows, 1500);
  EXPECT_LT(worst, 0.01);
}

// Pixels whose footprint lies inside one texture cell show that cell's
// albedo exactly, from the front and from behind (the plane is two-sided).
TEST(PlaneRenderTest, PixelsShowTheTextureOnBothSides) {
  const Camera camera = PinholeCamera();
  const CameraRayMap rays(camera);
  PlaneTextureOptions options;
  options.seed = 3;
  options.cell_size = 0.1;
  const BoardTexture texture = MakePlaneTexture(2.0, 1.6, options);
  for (double side : {1.0, -1.0}) {
    const Rigid3 T_cam_plane(ExpSO3(Eigen::Vector3d(side > 0 ? 0.0 : M_PI, 0, 0)) *
                                 ExpSO3(Eigen::Vector3d(0.2, -0.3, 0.1)),
                             Eigen::Vector3d(-0.9, -0.7 * side, 2.5));
    const std::vector<PlaneView> planes = {{&texture, T_cam_plane}};
    const BackgroundTexture background(2);
    const std::vector<double> image =
        RenderRadiance(rays, {}, planes, Eigen::Matrix3d::Identity(), background);
    const Rigid3 T_plane_cam = T_cam_plane.Inverse();
    int inside = 0, background_pixels = 0;
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        // The four corner hits of the pixel, in the plane.
        int cell_x = -1, cell_y = -1;
        bool one_cell = true, on_plane = true, any_on_plane = false;
        for (int c = 0; c < 4; ++c) {
          Eigen::Vector3d ray;
          ASSERT_TRUE(rays.CornerRay(u + c % 2, v + c / 2, &ray));
          const Eigen::Vector3d d = T_plane_cam.RotationMatrix() * ray;
          const Eigen::Vector3d o = T_plane_cam.translation;
          const Eigen::Vector3d hit = o - o.z() / d.z() * d;
          const bool hit_plane = texture.Contains(hit.x(), hit.y()) && -o.z() / d.z() > 0;
          on_plane = on_plane && hit_plane;
          any_on_plane = any_on_plane || hit_plane;
          const int cx = texture.CellX(hit.x()), cy = texture.CellY(hit.y());
          if (c == 0) cell_x = cx, cell_y = cy;
          one_cell = one_cell && cx == cell_x && cy == cell_y;
        }
        const double value = image[static_cast<size_t>(v) * camera.width + u];
        Eigen::Vector3d center;
        ASSERT_TRUE(rays.CenterRay(u, v, &center));
        if (on_plane && one_cell) {
          EXPECT_NEAR(value, Cell(texture, cell_x, cell_y), 1e-6) << u << "," << v;
          ++inside;
        } else if (!any_on_plane && !std::isfinite(SurfaceRange({}, planes, center))) {
          EXPECT_EQ(value, background.Radiance(center));
          ++background_pixels;
        }
      }
    }
    EXPECT_GT(inside, 50000);
    EXPECT_GT(background_pixels, 5000);
  }
}

// A board in front of a plane hides it, a plane in front of a board hides
// the board (pixels, visible corners and range agree).
TEST(PlaneRenderTest, NearestSurfaceWins) {
  const Camera camera = PinholeCamera();
  const CameraRayMap rays(camera);
  const Board board = MakeCheckerboard(CheckerboardParams{6, 8, 0.04, 0.04});
  const BoardTexture board_texture = MakeBoardTexture(board, {});
  const Rigid3 T_cam_board(ExpSO3(Eigen::Vector3d(M_PI, 0, 0)), Eigen::Vector3d(-0.14, 0.1, 0.8));
  const std::vector<BoardView> boards = {{&board, &board_texture, T_cam_board}};
  PlaneTextureOptions options;
  options.cell_size = 0.05;
  const BoardTexture wall = MakePlaneTexture(4.0, 3.0, options);
  const BackgroundTexture background(4);
  // Wall 2 m away behind the board, filling the view.
  const std::vector<PlaneView> behind = {
      {&wall, Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-2, -1.5, 2))}};
  const std::vector<double> with_wall =
      RenderRadiance(rays, boards, behind, Eigen::Matrix3d::Identity(), background);
  const std::vector<double> alone =
      RenderRadiance(rays, boards, Eigen::Matrix3d::Identity(), background);
  const std::vector<double> range = RenderRange(rays, boards, behind);
  int board_pixels = 0, wall_pixels = 0;
  for (size_t i = 0; i < alone.size(); ++i) {
    Eigen::Vector3d ray;
    ASSERT_TRUE(rays.CenterRay(static_cast<int>(i % camera.width),
                               static_cast<int>(i / camera.width), &ray));
    const double board_range = SurfaceRange(boards, {}, ray);
    ASSERT_TRUE(std::isfinite(range[i]));  // the wall fills the view
    if (std::isfinite(board_range)) {
      EXPECT_EQ(range[i], board_range);
      ++board_pixels;
    } else {
      EXPECT_NEAR(range[i], 2.0 / ray.z(), 1e-9);
      ++wall_pixels;
    }
  }
  EXPECT_GT(board_pixels, 20000);
  EXPECT_GT(wall_pixels, 100000);
  // Inside the sheet (away from its edge) the board's pixels are unchanged.
  int same = 0, compared = 0;  // pixels well inside the board's sheet
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      Eigen::Vector3d ray;
      rays.CenterRay(u, v, &ray);
      bool deep = true;
      for (int du = -2; du <= 2 && deep; du += 4) {
        for (int dv = -2; dv <= 2 && deep; dv += 4) {
          Eigen::Vector3d r;
          deep = rays.CenterRay(std::clamp(u + du, 0, camera.width - 1),
                                std::clamp(v + dv, 0, camera.height - 1), &r) &&
                 std::isfinite(SurfaceRange(boards, {}, r));
        }
      }
      if (!deep) continue;
      ++compared;
      // The board covers the whole footprint: the wall behind adds at most the
      // rounding of the footprint areas (~1e-9 of the pixel).
      same += std::abs(with_wall[static_cast<size_t>(v) * camera.width + u] -
                       alone[static_cast<size_t>(v) * camera.width + u]) < 1e-6;
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_EQ(same, compared);
  EXPECT_EQ(VisibleCorners(camera, boards, behind).size(), 48u);
  // A panel at 0.5 m covering the board's left half (camera x < 0) hides the
  // corners behind it, and only those.
  const std::vector<PlaneView> panel = {
      {&wall, Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-4.0, -1.5, 0.5))}};
  const std::vector<CornerTruth> visible = VisibleCorners(camera, boards, panel);
  for (const CornerTruth& c : visible)
    EXPECT_GT((T_cam_board * board.CornerPoint(c.corner_id)).x(), 0.0);
  int right = 0;
  for (const auto& [id, point] : board.corners()) right += (T_cam_board * point).x() > 0.0;
  EXPECT_EQ(static_cast<int>(visible.size()), right);
  const std::vector<double> occluded =
      RenderRadiance(rays, boards, panel, Eigen::Matrix3d::Identity(), background);
  const std::vector<double> panel_alone =
      RenderRadiance(rays, {}, panel, Eigen::Matrix3d::Identity(), background);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < 300; ++u) {  // left of the panel's edge (u = 319.5)
      ASSERT_NEAR(occluded[static_cast<size_t>(v) * camera.width + u],
                  panel_alone[static_cast<size_t>(v) * camera.width + u], 1e-6)
          << u << "," << v;
    }
  }
}

// The VO set's shipped cam1 frames: Shi-Tomasi corners everywhere, and
// pyramidal KLT tracks between consecutive frames land where the ground
// truth (rig poses, camera chain, planes) projects the features' 3D points.
TEST(PlaneRenderTest, KltTracksOnTheVoSetFollowTheGroundTruth) {
  const fs::path set = fs::path(RIGCAL_TEST_IMAGES_DIR) / "nonoverlap_board_and_scene";
  const Scene scene = ReadSceneYaml((set / "scene.yaml").string());
  const Trajectory poses = ReadPosesCsv((set / "groundtruth/rig_poses.csv").string());
  const std::vector<BoardTexture> board_textures = MakeBoardTextures(scene);
  const std::vector<BoardTexture> plane_textures = MakePlaneTextures(scene);
  const Camera& camera = scene.cameras[1];
  std::vector<double> errors, flows;  // track errors and true feature motions, pixels
  int frames = 0;
  for (int k = 0; k + 1 < poses.NumFrames(); ++k) {
    const fs::path a = set / "cam1" / (std::to_string(poses.timestamps_ns[k]) + ".png");
    const fs::path b = set / "cam1" / (std::to_string(poses.timestamps_ns[k + 1]) + ".png");
    if (!fs::exists(a) || !fs::exists(b)) break;
    const cv::Mat image_a = cv::imread(a.string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat image_b = cv::imread(b.string(), cv::IMREAD_GRAYSCALE);
    std::vector<cv::Point2f> features;
    cv::goodFeaturesToTrack(image_a, features, 2000, 0.01, 8, cv::noArray(), 5);
    // Spread: features in every cell of an 8 x 5 grid over the image.
    std::vector<int> cells(40, 0);
    for (const cv::Point2f& f : features) {
      ++cells[std::min(4, static_cast<int>(f.y * 5 / camera.height)) * 8 +
              std::min(7, static_cast<int>(f.x * 8 / camera.width))];
    }
    EXPECT_GT(features.size(), 800u) << "frame " << k;
    EXPECT_GT(*std::min_element(cells.begin(), cells.end()), 5) << "frame " << k;
    std::vector<cv::Point2f> tracked;
    std::vector<uchar> status;
    std::vector<float> error;
    // 21 x 21 windows, 5 pyramid levels: the fastest frames move features by ~40 px.
    cv::calcOpticalFlowPyrLK(image_a, image_b, features, tracked, status, error, cv::Size(21, 21),
                             4);
    const std::vector<BoardView> boards =
        BoardViews(scene, board_textures, 1, poses.T_world_rig[k]);
    const std::vector<PlaneView> planes =
        PlaneViews(scene, plane_textures, 1, poses.T_world_rig[k]);
    // Frame k's cam1 frame to frame k+1's.
    const Rigid3 T_b_a = scene.T_cam_rig[1] * poses.T_world_rig[k + 1].Inverse() *
                         poses.T_world_rig[k] * scene.T_cam_rig[1].Inverse();
    for (size_t i = 0; i < features.size(); ++i) {
      if (!status[i]) continue;
      Eigen::Vector3d ray;
      if (!camera.Unproject(Eigen::Vector2d(features[i].x, features[i].y), &ray)) continue;
      const double range = SurfaceRange(boards, planes, ray);
      ASSERT_TRUE(std::isfinite(range));
      Eigen::Vector2d expected;
      if (!camera.Project(T_b_a * (range * ray), &expected)) continue;
      errors.push_back((expected - Eigen::Vector2d(tracked[i].x, tracked[i].y)).norm());
      flows.push_back((expected - Eigen::Vector2d(features[i].x, features[i].y)).norm());
    }
    ++frames;
  }
  ASSERT_GE(frames, 3);
  std::sort(errors.begin(), errors.end());
  std::sort(flows.begin(), flows.end());
  const double median = errors[errors.size() / 2], p90 = errors[errors.size() * 9 / 10];
  const double under_1px =
      static_cast<double>(std::lower_bound(errors.begin(), errors.end(), 1.0) - errors.begin()) /
      errors.size();
  std::printf(
      "KLT on cam1: %zu tracks over %d frame pairs (true motion median %.1f px, max %.1f px), "
      "error median %.3f px, 90%% %.3f px, %.1f%% under 1 px\n",
      errors.size(), frames, flows[flows.size() / 2], flows.back(), median, p90, 100.0 * under_1px);
  EXPECT_GT(flows[flows.size() / 2], 5.0);  // the camera does move
  EXPECT_LT(median, 0.12);
  EXPECT_LT(p90, 0.4);
  EXPECT_GT(under_1px, 0.93);
}

}  // namespace
}  // namespace rigcal
