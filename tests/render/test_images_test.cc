// The shipped rendered datasets (test_images/) are reproducible: rendering
// each scene's first frames again gives the same bytes, and the renderer's
// output does not depend on the thread count. Also checks the properties each
// set is shipped for (test_images/README.md).
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "rigcal/render/render_dataset.h"
#include "rigcal/render/scene.h"
#include "rigcal/util/atomic_file.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {
namespace fs = std::filesystem;

const std::string kTestImages = RIGCAL_TEST_IMAGES_DIR;
const char* kSets[] = {"stereo_aprilgrid", "stereo_checkerboard", "nonoverlap_aprilgrid",
                       "degenerate_translation", "fisheye_aprilgrid"};
constexpr int kRegeneratedFrames = 2;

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
    options.max_frames = kRegeneratedFrames;
    options.num_threads = 2;
    options.overwrite = true;
    RenderDataset(scene, options, out);
    for (size_t c = 0; c < scene.cameras.size(); ++c) {
      const std::string cam = "cam" + std::to_string(c);
      const std::vector<std::string> regenerated = Pngs(fs::path(out) / cam);
      const std::vector<std::string> all = Pngs(shipped / cam);
      ASSERT_EQ(regenerated.size(), static_cast<size_t>(kRegeneratedFrames));
      ASSERT_GE(all.size(), regenerated.size());
      for (const std::string& name : regenerated) {
        EXPECT_TRUE(ReadFileToString((fs::path(out) / cam / name).string()) ==
                    ReadFileToString((shipped / cam / name).string()))
            << cam << "/" << name << " differs from the shipped image";
      }
    }
    for (const char* file : {"target.yaml", "groundtruth/camchain.yaml", "groundtruth/boards.csv",
                             "groundtruth/board_to_board.csv"}) {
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
  const Scene scene =
      ReadSceneYaml((fs::path(kTestImages) / "stereo_checkerboard" / "scene.yaml").string());
  std::vector<std::string> outs;
  for (int threads : {1, 3}) {
    outs.push_back(testing::MakeTempDir("render_threads_" + std::to_string(threads)));
    RenderOptions options;
    options.max_frames = 3;
    options.num_threads = threads;
    options.overwrite = true;
    RenderDataset(scene, options, outs.back());
  }
  for (const char* cam : {"cam0", "cam1"}) {
    for (const std::string& name : Pngs(fs::path(outs[0]) / cam)) {
      EXPECT_TRUE(ReadFileToString((fs::path(outs[0]) / cam / name).string()) ==
                  ReadFileToString((fs::path(outs[1]) / cam / name).string()))
          << cam << "/" << name;
    }
  }
  EXPECT_EQ(ReadFileToString(outs[0] + "/groundtruth/corners.csv"),
            ReadFileToString(outs[1] + "/groundtruth/corners.csv"));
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
    EXPECT_GT(count, 300);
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

}  // namespace
}  // namespace rigcal
