// The shipped rendered datasets (test_images/) are reproducible: rendering
// each scene's first frames again gives the same bytes, and the renderer's
// output does not depend on the thread count. Also checks the properties each
// set is shipped for (test_images/README.md).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "rigcal/geometry/rotation.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/render/observe.h"
#include "rigcal/render/render_dataset.h"
#include "rigcal/render/renderer.h"
#include "rigcal/render/scene.h"
#include "rigcal/util/atomic_file.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {
namespace fs = std::filesystem;

const std::string kTestImages = RIGCAL_TEST_IMAGES_DIR;
const char* kSets[] = {"stereo_aprilgrid",     "stereo_checkerboard",
                       "nonoverlap_aprilgrid", "degenerate_translation",
                       "fisheye_aprilgrid",    "nonoverlap_board_and_scene",
                       "surround_aprilgrid",   "line_mixed",
                       "rig_board_and_scene"};
// The multi-camera sets ship one frame per camera (test_images/README.md).
int RegeneratedFrames(const std::string& set) {
  return set == "surround_aprilgrid" || set == "line_mixed" || set == "rig_board_and_scene" ? 1 : 2;
}

std::vector<std::string> Pngs(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() == ".png") names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

TEST(TestImagesTest, FirstFramesRegenerateByteForByte) {
  for (const char* set : kSets) {
    SCOPED_TRACE(set);
    const fs::path shipped = fs::path(kTestImages) / set;
    const Scene scene = ReadSceneYaml((shipped / "scene.yaml").string());
    const std::string out = testing::MakeTempDir(std::string("render_regen_") + set);
    RenderOptions options;
    options.max_frames = RegeneratedFrames(set);
    options.num_threads = 2;
    options.overwrite = true;
    RenderDataset(scene, options, out);
    for (size_t c = 0; c < scene.cameras.size(); ++c) {
      const std::string cam = "cam" + std::to_string(c);
      const std::vector<std::string> regenerated = Pngs(fs::path(out) / cam);
      const std::vector<std::string> all = Pngs(shipped / cam);
      ASSERT_EQ(regenerated.size(), static_cast<size_t>(RegeneratedFrames(set)));
      ASSERT_GE(all.size(), regenerated.size());
      for (const std::string& name : regenerated) {
        EXPECT_TRUE(ReadFileToString((fs::path(out) / cam / name).string()) ==
                    ReadFileToString((shipped / cam / name).string()))
            << cam << "/" << name << " differs from the shipped image";
      }
    }
    EXPECT_EQ(fs::exists(fs::path(out) / "groundtruth/planes.csv"), !scene.planes.empty());
    for (const char* file : {"target.yaml", "groundtruth/camchain.yaml", "groundtruth/boards.csv",
                             "groundtruth/board_to_board.csv", "groundtruth/planes.csv"}) {
      if (!fs::exists(shipped / file) && !fs::exists(fs::path(out) / file)) continue;
      EXPECT_EQ(ReadFileToString((fs::path(out) / file).string()),
                ReadFileToString((shipped / file).string()))
          << file;
    }
    // Per-frame ground truth: the first frames' lines open the shipped files.
    for (const char* file : {"groundtruth/rig_poses.csv", "groundtruth/cam_board_poses.csv",
                             "groundtruth/corners.csv"}) {
      EXPECT_TRUE(StartsWith(ReadFileToString((shipped / file).string()),
                             ReadFileToString((fs::path(out) / file).string())))
          << file;
    }
  }
}

TEST(TestImagesTest, OutputIsIndependentOfThreadCount) {
  // Boards only, and boards with scene planes.
  for (const char* set : {"stereo_checkerboard", "nonoverlap_board_and_scene"}) {
    SCOPED_TRACE(set);
    const Scene scene = ReadSceneYaml((fs::path(kTestImages) / set / "scene.yaml").string());
    std::vector<std::string> outs;
    for (int threads : {1, 3}) {
      outs.push_back(
          testing::MakeTempDir(std::string("render_threads_") + set + std::to_string(threads)));
      RenderOptions options;
      options.max_frames = 3;
      options.num_threads = threads;
      options.overwrite = true;
      RenderDataset(scene, options, outs.back());
    }
    for (const char* cam : {"cam0", "cam1"}) {
      const std::vector<std::string> names = Pngs(fs::path(outs[0]) / cam);
      ASSERT_EQ(names.size(), 3u);
      for (const std::string& name : names) {
        EXPECT_TRUE(ReadFileToString((fs::path(outs[0]) / cam / name).string()) ==
                    ReadFileToString((fs::path(outs[1]) / cam / name).string()))
            << cam << "/" << name;
      }
    }
    EXPECT_EQ(ReadFileToString(outs[0] + "/groundtruth/corners.csv"),
              ReadFileToString(outs[1] + "/groundtruth/corners.csv"));
  }
}

TEST(TestImagesTest, RefusesToOverwriteWithoutForce) {
  const Scene scene =
      ReadSceneYaml((fs::path(kTestImages) / "fisheye_aprilgrid" / "scene.yaml").string());
  const std::string out = testing::MakeTempDir("render_no_force");
  testing::WriteTextFile(out + "/target.yaml", "target_type: aprilgrid\n");
  RenderOptions options;
  options.max_frames = 1;
  EXPECT_THROW(RenderDataset(scene, options, out), InputError);
  EXPECT_FALSE(fs::exists(out + "/cam0"));  // nothing written
}

// A board rendered in the apriltag flavour (1-bit border) is described as
// such in the dataset's target.yaml, so detection reads the right layout.
TEST(TestImagesTest, AprilTagFlavourDatasetHasTagBorderBits1) {
  for (const std::string flavour : {"apriltag", "kalibr"}) {
    const std::string text =
        "camchain: {cam0: {camera_model: pinhole, intrinsics: [300, 300, 159.5, 119.5], "
        "distortion_model: radtan, distortion_coeffs: [0, 0, 0, 0], resolution: [320, 240]}}\n"
        "target: {target_type: aprilgrid, tagCols: 3, tagRows: 2, tagSize: 0.05, tagSpacing: 0.3}\n"
        "boards: [{id: 0, flavour: " +
        flavour +
        ", T_world_board: {rotation: [3.141592653589793, 0, 0], "
        "translation: [-0.09, 0.0575, 0.5]}}]\n"
        "trajectory: {type: sweep, num_frames: 1, min_visible_fraction: 1.0}\n";
    const Scene scene = ParseSceneYaml(text, "inline.yaml", "");
    const std::string out = testing::MakeTempDir("render_flavour_" + flavour);
    RenderOptions options;
    options.overwrite = true;
    EXPECT_EQ(RenderDataset(scene, options, out).num_corners, 24);
    const TargetSet written = ReadTargetYaml(out + "/target.yaml");
    EXPECT_EQ(written.board(0).aprilgrid().tag_border_bits, flavour == "apriltag" ? 1 : 2)
        << flavour;
    EXPECT_EQ(ReadFileToString(out + "/target.yaml").find("tagBorderBits") != std::string::npos,
              flavour == "apriltag");
  }
}

// Ground truth is self-consistent: every listed corner is the projection of
// its board corner through the listed T_cam_board.
TEST(TestImagesTest, ShippedCornersAreProjectionsOfShippedPoses) {
  for (const char* set : kSets) {
    SCOPED_TRACE(set);
    const fs::path shipped = fs::path(kTestImages) / set;
    const Scene scene = ReadSceneYaml((shipped / "scene.yaml").string());
    std::map<std::tuple<std::string, int, int>, Rigid3> poses;
    std::istringstream pose_lines(ReadFileToString((shipped / "groundtruth/cam_board_poses.csv").string()));
    std::string line;
    while (std::getline(pose_lines, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> f;
      std::stringstream ss(line);
      std::string item;
      while (std::getline(ss, item, ',')) f.push_back(item);
      ASSERT_EQ(f.size(), 11u);
      poses[{f[0], std::stoi(f[1]), std::stoi(f[2])}] =
          Rigid3(Eigen::Quaterniond(std::stod(f[10]), std::stod(f[7]), std::stod(f[8]), std::stod(f[9])),
                 Eigen::Vector3d(std::stod(f[4]), std::stod(f[5]), std::stod(f[6])));
    }
    std::istringstream corner_lines(ReadFileToString((shipped / "groundtruth/corners.csv").string()));
    int count = 0;
    std::set<std::string> stems;
    for (const std::string& name : Pngs(shipped / "cam0")) stems.insert(name.substr(0, name.size() - 4));
    while (std::getline(corner_lines, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> f;
      std::stringstream ss(line);
      std::string item;
      while (std::getline(ss, item, ',')) f.push_back(item);
      ASSERT_EQ(f.size(), 6u);
      ASSERT_TRUE(stems.count(f[0])) << "corner of a frame without an image: " << f[0];
      const int cam = std::stoi(f[1]), board_id = std::stoi(f[2]), corner_id = std::stoi(f[3]);
      const Board* board = scene.targets.FindBoardById(board_id);
      ASSERT_NE(board, nullptr);
      const Eigen::Vector2d expected =
          scene.cameras[cam].Project(poses.at({f[0], cam, board_id}) * board->CornerPoint(corner_id));
      EXPECT_NEAR(std::stod(f[4]), expected.x(), 1e-9);
      EXPECT_NEAR(std::stod(f[5]), expected.y(), 1e-9);
      ++count;
    }
    EXPECT_GT(count, 250);  // one frame of two 144-corner views at least
  }
}

TEST(TestImagesTest, NonOverlapAndDegenerateSetsHaveTheirMotion) {
  const fs::path root(kTestImages);
  // Full trajectories (30 frames), not only the shipped ones.
  const Scene nonoverlap = ReadSceneYaml((root / "nonoverlap_aprilgrid" / "scene.yaml").string());
  const Trajectory motion = MakeTrajectory(nonoverlap);
  ASSERT_EQ(motion.NumFrames(), 30);
  std::vector<Eigen::Vector3d> axes;
  for (int k = 1; k < motion.NumFrames(); ++k) {
    const Rigid3 relative = motion.T_world_rig[k - 1].Inverse() * motion.T_world_rig[k];
    const double angle = RotationAngle(relative);
    EXPECT_GE(angle, 20.0 * M_PI / 180.0 - 1e-12);
    EXPECT_LE(angle, 60.0 * M_PI / 180.0 + 1e-12);
    axes.push_back(Eigen::AngleAxisd(relative.rotation).axis());
  }
  // Varied axes: some pair of motion axes is at least 30 degrees apart (up to sign).
  double widest = 0.0;
  for (const auto& a : axes) {
    for (const auto& b : axes) widest = std::max(widest, std::acos(std::min(1.0, std::abs(a.dot(b)))));
  }
  EXPECT_GT(widest, 30.0 * M_PI / 180.0);
  // Each camera sees only its own board (shipped ground truth).
  std::istringstream lines(
      ReadFileToString((root / "nonoverlap_aprilgrid/groundtruth/cam_board_poses.csv").string()));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    int cam = 0, board = 0, visible = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%*[^,],%d,%d,%d", &cam, &board, &visible), 3);
    if (cam == board) {
      EXPECT_GT(visible, 40) << line;
    } else {
      EXPECT_EQ(visible, 0) << line;
    }
  }
  const Scene degenerate = ReadSceneYaml((root / "degenerate_translation" / "scene.yaml").string());
  const Trajectory translation = MakeTrajectory(degenerate);
  for (int k = 1; k < translation.NumFrames(); ++k) {
    EXPECT_LT(RotationDistance(translation.T_world_rig[0], translation.T_world_rig[k]), 1e-12);
    EXPECT_GT(TranslationDistance(translation.T_world_rig[k - 1], translation.T_world_rig[k]), 0.01);
  }
}

struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void Add(double x) {
    min = std::min(min, x);
    max = std::max(max, x);
  }
};

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double Deg(double radians) { return radians * 180.0 / M_PI; }

// The VO set (all 120 frames of its trajectory, not only the shipped ones):
// small steps between consecutive frames, large motions between frames 10-15
// apart about varied axes, cam0 sees its board in every frame, cam1 sees no
// board and has texture at a finite range in every pixel.
TEST(TestImagesTest, BoardAndSceneSetHasItsMotionAndViews) {
  const Scene scene =
      ReadSceneYaml((fs::path(kTestImages) / "nonoverlap_board_and_scene" / "scene.yaml").string());
  const Trajectory motion = MakeTrajectory(scene);
  ASSERT_EQ(motion.NumFrames(), 120);
  ASSERT_EQ(scene.planes.size(), 6u);
  auto angles = [&](int gap) {
    std::vector<double> out;
    for (int k = 0; k + gap < motion.NumFrames(); ++k) {
      out.push_back(RotationDistance(motion.T_world_rig[k], motion.T_world_rig[k + gap]));
    }
    return out;
  };
  for (int gap : {1, 10, 15, 20}) {
    const std::vector<double> a = angles(gap);
    std::printf("rotation k -> k+%d: min %.2f, median %.2f, max %.2f deg\n", gap,
                Deg(*std::min_element(a.begin(), a.end())), Deg(Median(a)),
                Deg(*std::max_element(a.begin(), a.end())));
  }
  const std::vector<double> step = angles(1), ten = angles(10), fifteen = angles(15),
                            twenty = angles(20);
  EXPECT_GE(Deg(*std::min_element(step.begin(), step.end())), 0.5);
  EXPECT_LE(Deg(*std::max_element(step.begin(), step.end())), 5.0);
  EXPECT_GE(Deg(Median(step)), 1.0);
  EXPECT_LE(Deg(Median(step)), 4.0);
  EXPECT_GE(Deg(Median(ten)), 20.0);
  EXPECT_LE(Deg(Median(fifteen)), 60.0);
  // Most pairs 10-15 frames apart turn by 20-60 degrees (Model C's range).
  int in_range = 0, pairs = 0;
  for (const std::vector<double>* a : {&ten, &fifteen, &twenty}) {
    for (double angle : *a) {
      in_range += Deg(angle) >= 20.0 && Deg(angle) <= 60.0;
      ++pairs;
    }
  }
  std::printf("pairs 10, 15 or 20 frames apart turning 20-60 deg: %d of %d\n", in_range, pairs);
  EXPECT_GT(in_range, pairs * 3 / 4);
  // Rotation axes of the 15-frame motions spread over at least two directions:
  // the scatter matrix of the axes has a second eigenvalue well above zero.
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int k = 0; k + 15 < motion.NumFrames(); ++k) {
    const Eigen::Vector3d axis =
        Eigen::AngleAxisd((motion.T_world_rig[k].Inverse() * motion.T_world_rig[k + 15]).rotation)
            .axis();
    scatter += axis * axis.transpose();
  }
  const Eigen::Vector3d eigen =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  const double total = eigen.sum();
  std::printf("15-frame rotation axes: scatter eigenvalue shares %.2f %.2f %.2f\n",
              eigen[2] / total, eigen[1] / total, eigen[0] / total);
  EXPECT_GT(eigen[1] / total, 0.15);
  // Translation of the rig (cam0) and of cam1.
  Range x, y, z, cam0_step, cam1_step, cam1_ten;
  const Rigid3 T_rig_cam1 = scene.T_cam_rig[1].Inverse();
  for (int k = 0; k < motion.NumFrames(); ++k) {
    const Eigen::Vector3d& p = motion.T_world_rig[k].translation;
    x.Add(p.x());
    y.Add(p.y());
    z.Add(p.z());
    if (k > 0) {
      cam0_step.Add(TranslationDistance(motion.T_world_rig[k - 1], motion.T_world_rig[k]));
      cam1_step.Add(TranslationDistance(motion.T_world_rig[k - 1] * T_rig_cam1,
                                        motion.T_world_rig[k] * T_rig_cam1));
    }
    if (k >= 10) {
      cam1_ten.Add(TranslationDistance(motion.T_world_rig[k - 10] * T_rig_cam1,
                                       motion.T_world_rig[k] * T_rig_cam1));
    }
  }
  std::printf(
      "rig position x [%.3f, %.3f], y [%.3f, %.3f], z [%.3f, %.3f] m; consecutive steps cam0 "
      "%.3f-%.3f m, cam1 %.3f-%.3f m; cam1 over 10 frames %.3f-%.3f m\n",
      x.min, x.max, y.min, y.max, z.min, z.max, cam0_step.min, cam0_step.max, cam1_step.min,
      cam1_step.max, cam1_ten.min, cam1_ten.max);
  EXPECT_GT(std::min({x.max - x.min, y.max - y.min, z.max - z.min}), 0.05);
  EXPECT_GT(cam1_ten.min, 0.015);  // VO baselines of cm to dm
  // Views: cam0's board, cam1's corridor.
  const std::vector<BoardTexture> board_textures = MakeBoardTextures(scene);
  const std::vector<BoardTexture> plane_textures = MakePlaneTextures(scene);
  const CameraRayMap cam1_rays(scene.cameras[1], 2);
  const Board& board = scene.boards[0].board;
  const BoardTexture& sheet = board_textures[0];
  Range cam0_fraction, cam1_range;
  std::vector<double> flow;
  for (int k = 0; k < motion.NumFrames(); ++k) {
    const Rigid3& T = motion.T_world_rig[k];
    const std::vector<CornerTruth> cam0 =
        VisibleCorners(scene.cameras[0], BoardViews(scene, board_textures, 0, T),
                       PlaneViews(scene, plane_textures, 0, T));
    cam0_fraction.Add(static_cast<double>(cam0.size()) / board.NumCorners());
    const std::vector<BoardView> boards1 = BoardViews(scene, board_textures, 1, T);
    const std::vector<PlaneView> planes1 = PlaneViews(scene, plane_textures, 1, T);
    EXPECT_TRUE(VisibleCorners(scene.cameras[1], boards1, planes1).empty()) << "frame " << k;
    // The whole sheet lies behind cam1: no part of the board can reach its image.
    for (double sx : {sheet.x_breaks.front(), sheet.x_breaks.back()}) {
      for (double sy : {sheet.y_breaks.front(), sheet.y_breaks.back()}) {
        EXPECT_LT((boards1[0].T_cam_board * Eigen::Vector3d(sx, sy, 0)).z(), 0.0) << "frame " << k;
      }
    }
    int background_pixels = 0;
    for (double range : RenderRange(cam1_rays, boards1, planes1)) {
      if (std::isfinite(range)) {
        cam1_range.Add(range);
      } else {
        ++background_pixels;
      }
    }
    EXPECT_EQ(background_pixels, 0) << "frame " << k;
    // True image motion of cam1 to the next frame, on a 16 x 10 grid of pixels.
    if (k + 1 < motion.NumFrames()) {
      const Rigid3 T_next_this = scene.T_cam_rig[1] * motion.T_world_rig[k + 1].Inverse() * T *
                                 scene.T_cam_rig[1].Inverse();
      for (int i = 0; i < 16; ++i) {
        for (int j = 0; j < 10; ++j) {
          const Eigen::Vector2d pixel(24 + 44.0 * i, 24 + 48.0 * j);
          Eigen::Vector3d ray, point;
          Eigen::Vector2d next;
          ASSERT_TRUE(scene.cameras[1].Unproject(pixel, &ray));
          point = SurfaceRange(boards1, planes1, ray) * ray;
          if (scene.cameras[1].Project(T_next_this * point, &next))
            flow.push_back((next - pixel).norm());
        }
      }
    }
  }
  std::sort(flow.begin(), flow.end());
  std::printf(
      "cam1 image motion between consecutive frames: median %.1f px, 95%% %.1f px, max %.1f px\n",
      flow[flow.size() / 2], flow[flow.size() * 95 / 100], flow.back());
  EXPECT_LT(flow.back(), 60.0);  // trackable by a pyramidal KLT (render/plane_test)
  std::printf("cam0 sees %.1f-%.1f%% of its board's corners; cam1 range %.2f-%.2f m\n",
              100.0 * cam0_fraction.min, 100.0 * cam0_fraction.max, cam1_range.min, cam1_range.max);
  EXPECT_GE(cam0_fraction.min, 0.9);
  EXPECT_GT(cam1_range.min, 1.0);
  EXPECT_LT(cam1_range.max, 6.0);
}

// The benchmarks' own scenes (tools/bench/scenes/, no shipped frames) stay valid: each reads
// and makes its trajectory. line_stereo_down has the views bench_multicam relies on: the outer
// cameras share board 0 in every frame, and the middle camera sees board 1 only.
TEST(TestImagesTest, BenchmarkScenesMakeTheirTrajectories) {
  const fs::path scenes = fs::path(kTestImages) / ".." / "tools" / "bench" / "scenes";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(scenes)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scene scene = ReadSceneYaml(entry.path().string());
    const Trajectory trajectory = MakeTrajectory(scene);
    EXPECT_GE(trajectory.T_world_rig.size(), 40u);
    ++count;
  }
  EXPECT_GE(count, 3);
  const Scene bar = ReadSceneYaml((scenes / "line_stereo_down.yaml").string());
  const std::vector<CameraObservations> obs = ObserveScene(bar, MakeTrajectory(bar), 0.0, 1);
  ASSERT_EQ(obs.size(), 3u);
  for (size_t f = 0; f < obs[0].frames.size(); ++f) {
    auto boards = [&](int c) {
      std::set<int> ids;
      for (const BoardObservation& b : obs[c].frames[f].result.boards) ids.insert(b.board_id);
      return ids;
    };
    EXPECT_EQ(boards(0), std::set<int>{0}) << f;
    EXPECT_EQ(boards(1), std::set<int>{1}) << f;
    EXPECT_EQ(boards(2), std::set<int>{0}) << f;
  }
}

}  // namespace
}  // namespace rigcal
