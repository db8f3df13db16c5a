#include "rigcal/render/scene.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rigcal/geometry/rotation.h"
#include "rigcal/util/error.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

const char* kCamchain = R"(cam0:
  camera_model: pinhole
  intrinsics: [500, 500, 320, 240]
  distortion_model: radtan
  distortion_coeffs: [0, 0, 0, 0]
  resolution: [640, 480]
cam1:
  camera_model: pinhole
  intrinsics: [500, 500, 320, 240]
  distortion_model: radtan
  distortion_coeffs: [0, 0, 0, 0]
  resolution: [640, 480]
  T_cn_cnm1:
  - [1, 0, 0, -0.1]
  - [0, 1, 0, 0]
  - [0, 0, 1, 0]
  - [0, 0, 0, 1]
)";

const char* kTarget = "target_type: checkerboard\ntargetCols: 8\ntargetRows: 6\n"
                      "rowSpacingMeters: 0.04\ncolSpacingMeters: 0.04\n";

std::string SceneText(const std::string& trajectory = "trajectory: {type: listed, poses: poses.csv}\n",
                      const std::string& extra = "") {
  return "seed: 3\ncamchain: camchain.yaml\ntarget: target.yaml\n"
         "boards:\n  - id: 0\n    T_world_board: {rotation: [3.141592653589793, 0, 0], "
         "translation: [-0.14, 0.1, 0.8]}\n" +
         trajectory + extra;
}

class SceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("render_scene_test");
    testing::WriteTextFile(dir_ + "/camchain.yaml", kCamchain);
    testing::WriteTextFile(dir_ + "/target.yaml", kTarget);
    testing::WriteTextFile(dir_ + "/poses.csv",
                           "# timestamp_ns,tx,ty,tz,qx,qy,qz,qw\n10,0,0,0,0,0,0,1\n20,0.01,0,0,0,0,0,1\n");
  }
  Scene Parse(const std::string& text) { return ParseSceneYaml(text, dir_ + "/scene.yaml", dir_); }
  // Parses `text` expecting an InputError whose field is `field`.
  void ExpectError(const std::string& text, const std::string& field, const std::string& file = "") {
    try {
      Parse(text);
      ADD_FAILURE() << "no error for field " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.file(), file.empty() ? dir_ + "/scene.yaml" : file) << e.what();
    }
  }
  std::string dir_;
};

TEST_F(SceneTest, ReadsReferencedFilesAndListedPoses) {
  const Scene scene = Parse(SceneText());
  ASSERT_EQ(scene.cameras.size(), 2u);
  EXPECT_NEAR(scene.T_cam_rig[1].translation.x(), -0.1, 1e-15);
  EXPECT_EQ(scene.boards.size(), 1u);
  EXPECT_TRUE(scene.boards[0].board.IsCheckerboard());
  const Trajectory trajectory = MakeTrajectory(scene);
  ASSERT_EQ(trajectory.NumFrames(), 2);
  EXPECT_EQ(trajectory.timestamps_ns[1], 20);
  EXPECT_EQ(ParsePosesCsv(PosesCsvToString(trajectory), "x").T_world_rig[1].translation,
            trajectory.T_world_rig[1].translation);
}

TEST_F(SceneTest, InlineCamchainAndTarget) {
  std::string text = "camchain:\n";
  for (const std::string& line : {std::string(kCamchain)}) {
    size_t start = 0;
    while (start < line.size()) {
      const size_t end = line.find('\n', start);
      text += "  " + line.substr(start, end - start) + "\n";
      start = end + 1;
    }
  }
  text += "target: {target_type: aprilgrid, tagCols: 3, tagRows: 2, tagSize: 0.05, tagSpacing: 0.3}\n"
          "boards: [{id: 0, flavour: apriltag, margin: 0.01, T_world_board: {rotation: [0, 0, 0], "
          "translation: [0, 0, 1]}}]\n"
          "trajectory: {type: listed, poses: poses.csv}\nimage: {blur_sigma: 0.5, noise_sigma: 1}\n";
  const Scene scene = Parse(text);
  EXPECT_EQ(scene.cameras.size(), 2u);
  EXPECT_EQ(scene.boards[0].texture.flavour, BoardFlavour::kAprilTag);
  EXPECT_EQ(scene.image.blur_sigma, 0.5);
}

TEST_F(SceneTest, SweepIsSeededAndHonoursTheConstraints) {
  const std::string sweep =
      "trajectory: {type: sweep, num_frames: 8, start_time_ns: 100, frame_period_ns: 5, "
      "pivot: [0.14, -0.1, 0.8], max_tilt: 0.4, max_roll: 0.5, rotation_step: [0.2, 0.6], "
      "min_visible_fraction: 1.0}\n";
  const Trajectory a = MakeTrajectory(Parse(SceneText(sweep)));
  const Trajectory b = MakeTrajectory(Parse(SceneText(sweep)));
  ASSERT_EQ(a.NumFrames(), 8);
  EXPECT_EQ(a.timestamps_ns[2], 110);
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(a.T_world_rig[k].translation, b.T_world_rig[k].translation);
    if (k > 0) {
      const double step = RotationDistance(a.T_world_rig[k - 1], a.T_world_rig[k]);
      EXPECT_GE(step, 0.2);
      EXPECT_LE(step, 0.6);
    }
  }
  const Trajectory c = MakeTrajectory(Parse("seed: 4\n" + SceneText(sweep).substr(8)));
  EXPECT_NE(a.T_world_rig[3].translation, c.T_world_rig[3].translation);
  // Impossible constraints: a clear error, not a hang.
  const std::string impossible =
      "trajectory: {type: sweep, num_frames: 3, max_tilt: 0.1, rotation_step: [1.0, 1.2], "
      "max_attempts_per_frame: 50}\n";
  try {
    MakeTrajectory(Parse(SceneText(impossible)));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "trajectory");
  }
}

TEST_F(SceneTest, StrictErrorsNameFileAndKey) {
  ExpectError(SceneText() + "colour: red\n", "colour");
  ExpectError(SceneText("trajectory: {type: listed, poses: poses.csv, speed: 2}\n"), "trajectory.speed");
  ExpectError(SceneText("trajectory: {type: spiral}\n"), "trajectory.type");
  ExpectError(SceneText("trajectory: {type: sweep, num_frames: 0}\n"), "trajectory.num_frames");
  ExpectError(SceneText("trajectory: {type: sweep, num_frames: 3, max_tilt: abc}\n"),
              "trajectory.max_tilt");
  ExpectError(SceneText("trajectory: {type: sweep, num_frames: 3, rotation_step: [0.5, 0.1]}\n"),
              "trajectory.rotation_step");
  ExpectError(SceneText() + "image: {blur_sigma: -1}\n", "image.blur_sigma");
  ExpectError(SceneText() + "image: {gamma: 2}\n", "image.gamma");
  ExpectError("camchain: camchain.yaml\ntarget: target.yaml\nboards: []\n"
              "trajectory: {type: listed, poses: poses.csv}\n",
              "boards");
  std::string bad_board = SceneText();
  bad_board.replace(bad_board.find("id: 0"), 5, "id: 4");
  ExpectError(bad_board, "boards[0].id");
  std::string bad_flavour = SceneText();
  bad_flavour.replace(bad_flavour.find("    T_world_board"), 0, "    flavour: kalibr\n");
  ExpectError(bad_flavour, "boards[0].flavour");  // checkerboards have no flavour
  std::string bad_pose = SceneText();
  bad_pose.replace(bad_pose.find("rotation: [3.141592653589793, 0, 0]"), 35, "rotation: [1, 2]");
  ExpectError(bad_pose, "boards[0].T_world_board.rotation");
  ExpectError("seed: [1\n", "");  // YAML syntax
}

TEST_F(SceneTest, ReferencedFileProblemsNameThatFile) {
  std::string missing = SceneText();
  missing.replace(missing.find("camchain.yaml"), 13, "nothere.yaml");
  try {
    Parse(missing);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir_ + "/nothere.yaml");
  }
  // A camera without its rig pose cannot be rendered.
  std::string chain = kCamchain;
  testing::WriteTextFile(dir_ + "/camchain.yaml", chain.substr(0, chain.find("  T_cn_cnm1")));
  ExpectError(SceneText(), "cam1.T_cn_cnm1", dir_ + "/camchain.yaml");
  testing::WriteTextFile(dir_ + "/poses.csv", "10,0,0,0,0,0,0,1\n5,0,0,0,0,0,0,1\n");
  testing::WriteTextFile(dir_ + "/camchain.yaml", kCamchain);
  try {
    Parse(SceneText());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir_ + "/poses.csv");
    EXPECT_EQ(e.field(), "line 2");
  }
}

const char* kPlanes =
    "planes:\n"
    "  - id: 0\n"
    "    T_world_plane: {rotation: [0, 0, 0], translation: [-1, -1, -2]}\n"
    "    size: [2, 1.5]\n"
    "    texture: {seed: 5, cell_size: 0.05, levels: 3, split_probability: 0.5}\n"
    "  - id: 3\n"
    "    T_world_plane: {rotation: [0, 1.5707963267948966, 0], translation: [1, -1, 0]}\n"
    "    size: [2, 2]\n";

TEST_F(SceneTest, ReadsPlanes) {
  const Scene scene = Parse(SceneText("trajectory: {type: listed, poses: poses.csv}\n", kPlanes));
  ASSERT_EQ(scene.planes.size(), 2u);
  EXPECT_EQ(scene.planes[1].id, 3);
  EXPECT_EQ(scene.planes[0].size, Eigen::Vector2d(2, 1.5));
  EXPECT_EQ(scene.planes[0].texture.seed, 5u);
  EXPECT_EQ(scene.planes[0].texture.cell_size, 0.05);
  EXPECT_EQ(scene.planes[0].texture.levels, 3);
  EXPECT_EQ(scene.planes[0].texture.split_probability, 0.5);
  EXPECT_EQ(scene.planes[1].texture.cell_size, PlaneTextureOptions().cell_size);
  EXPECT_NEAR(scene.planes[1].T_world_plane.RotationMatrix()(0, 2), 1.0, 1e-15);
  // Default texture seeds differ between planes and follow the scene seed.
  const Scene other = Parse(
      "seed: 4\n" + SceneText("trajectory: {type: listed, poses: poses.csv}\n", kPlanes).substr(8));
  EXPECT_NE(scene.planes[1].texture.seed, other.planes[1].texture.seed);
  EXPECT_EQ(scene.planes[0].texture.seed, other.planes[0].texture.seed);  // given
  const std::vector<BoardTexture> textures = MakePlaneTextures(scene);
  ASSERT_EQ(textures.size(), 2u);
  EXPECT_EQ(textures[0].NumCellsX(), 40);
  EXPECT_EQ(textures[0].NumCellsY(), 30);
  EXPECT_EQ(textures[0].x_breaks.back(), 2.0);
}

TEST_F(SceneTest, PlaneErrorsNameTheKey) {
  const std::string listed = "trajectory: {type: listed, poses: poses.csv}\n";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string planes = kPlanes;
    const size_t at = planes.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    planes.replace(at, from.size(), to);
    return SceneText(listed, planes);
  };
  ExpectError(SceneText(listed, "planes: {id: 0}\n"), "planes");
  ExpectError(with("size: [2, 2]", "size: [2, -2]"), "planes[1].size[1]");
  ExpectError(with("size: [2, 2]", "size: [2]"), "planes[1].size");
  ExpectError(with("size: [2, 2]", "size: [2, x]"), "planes[1].size[1]");
  ExpectError(with("    size: [2, 2]\n", ""), "planes[1].size");
  ExpectError(with("id: 3", "id: 0"), "planes[1].id");
  ExpectError(with("id: 3", "id: -1"), "planes[1].id");
  ExpectError(with("id: 3", "colour: 3"), "planes[1].colour");
  ExpectError(with("rotation: [0, 1.5707963267948966, 0]", "rotation: [0, 1]"),
              "planes[1].T_world_plane.rotation");
  ExpectError(with("cell_size: 0.05", "cell_size: 0"), "planes[0].texture.cell_size");
  ExpectError(with("cell_size: 0.05", "cell_size: 0.0001"),
              "planes[0].texture.cell_size");  // too many cells
  ExpectError(with("levels: 3", "levels: 0"), "planes[0].texture.levels");
  ExpectError(with("split_probability: 0.5", "split_probability: 1.5"),
              "planes[0].texture.split_probability");
  ExpectError(with("seed: 5", "seed: -5"), "planes[0].texture.seed");
  ExpectError(with("seed: 5", "hue: 5"), "planes[0].texture.hue");
}

TEST_F(SceneTest, AprilTagFlavourWritesOneBitBorder) {
  const std::string listed = "trajectory: {type: listed, poses: poses.csv}\n";
  auto scene_text = [&](const std::string& target, const std::string& flavour) {
    return "camchain: camchain.yaml\ntarget: {target_type: aprilgrid, tagCols: 3, tagRows: 2, "
           "tagSize: 0.05, tagSpacing: 0.3" +
           target + "}\nboards: [{id: 0, " + flavour +
           "T_world_board: {rotation: [0, 0, 0], translation: [0, 0, 1]}}]\n" + listed;
  };
  EXPECT_EQ(
      Parse(scene_text("", "flavour: apriltag, ")).targets.board(0).aprilgrid().tag_border_bits, 1);
  EXPECT_EQ(
      Parse(scene_text("", "flavour: apriltag, ")).boards[0].board.aprilgrid().tag_border_bits, 1);
  EXPECT_EQ(Parse(scene_text("", "")).targets.board(0).aprilgrid().tag_border_bits, 2);
  EXPECT_EQ(Parse(scene_text("", "flavour: kalibr, ")).targets.board(0).aprilgrid().tag_border_bits,
            2);
  const Scene from_target = Parse(scene_text(", tagBorderBits: 1", ""));
  EXPECT_EQ(from_target.boards[0].texture.flavour, BoardFlavour::kAprilTag);
  ExpectError(scene_text(", tagBorderBits: 1", "flavour: kalibr, "), "boards[0].flavour");
}

// A scene whose cam1 looks away from the board (turned 180 degrees about y),
// so only cam0 can see it.
const char* kBackToBack = R"(cam0:
  camera_model: pinhole
  intrinsics: [500, 500, 320, 240]
  distortion_model: radtan
  distortion_coeffs: [0, 0, 0, 0]
  resolution: [640, 480]
cam1:
  camera_model: pinhole
  intrinsics: [500, 500, 320, 240]
  distortion_model: radtan
  distortion_coeffs: [0, 0, 0, 0]
  resolution: [640, 480]
  T_cn_cnm1:
  - [-1, 0, 0, 0.05]
  - [0, 1, 0, 0]
  - [0, 0, -1, -0.1]
  - [0, 0, 0, 1]
)";

TEST_F(SceneTest, SmoothTrajectoryMeetsItsStepBounds) {
  testing::WriteTextFile(dir_ + "/camchain.yaml", kBackToBack);
  const std::string smooth =
      "trajectory: {type: smooth, num_frames: 80, start_time_ns: 100, frame_period_ns: 5, "
      "pivot: [0, 0, 0.8], rotation_amplitude: [0.2, 0.25, 0.5], rotation_period: [40, 35, 60], "
      "translation_amplitude: [0.03, 0.02, 0.04], translation_period: [30, 50, 45], "
      "rotation_step: [0.01, 0.08], min_visible_fraction: 0.9, board_cameras: [0], "
      "boardless_cameras: [1]}\n";
  const Scene scene = Parse(SceneText(smooth));
  EXPECT_EQ(scene.trajectory_type, TrajectoryType::kSmooth);
  const Trajectory a = MakeTrajectory(scene);
  const Trajectory b = MakeTrajectory(scene);
  ASSERT_EQ(a.NumFrames(), 80);
  EXPECT_EQ(a.timestamps_ns[3], 115);
  double max_step = 0.0, min_step = 1e9, max_ten = 0.0;
  for (int k = 0; k < a.NumFrames(); ++k) {
    EXPECT_EQ(a.T_world_rig[k].translation, b.T_world_rig[k].translation);
    if (k > 0) {
      const double step = RotationDistance(a.T_world_rig[k - 1], a.T_world_rig[k]);
      min_step = std::min(min_step, step);
      max_step = std::max(max_step, step);
    }
    if (k >= 10)
      max_ten = std::max(max_ten, RotationDistance(a.T_world_rig[k - 10], a.T_world_rig[k]));
  }
  std::printf("smooth: step %.4f-%.4f rad, 10-frame max %.3f rad\n", min_step, max_step, max_ten);
  EXPECT_GE(min_step, 0.01);
  EXPECT_LE(max_step, 0.08);
  EXPECT_GT(max_ten, 0.35);  // large motions over 10 frames
  // The documented speed bound, about one fixed axis: |r(k+1) - r(k)| <= 7.45 A / P, and
  // the bound is nearly reached over enough frames.
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();
    amplitude[axis] = 0.4;
    const std::string one_axis =
        "trajectory: {type: smooth, num_frames: 400, rotation_amplitude: [" +
        std::to_string(amplitude[0]) + ", " + std::to_string(amplitude[1]) + ", " +
        std::to_string(amplitude[2]) +
        "], rotation_period: [30, 30, 30], pivot: [0, 0, 0.8], min_visible_fraction: 0.01, "
        "boardless_cameras: [1]}\n";
    const Trajectory t = MakeTrajectory(Parse(SceneText(one_axis)));
    const double bound = 0.4 * 2.0 * M_PI / 30.0 * (0.7 + 0.3 / (0.5 * (std::sqrt(5.0) - 1.0)));
    double fastest = 0.0, largest = 0.0;
    for (int k = 1; k < t.NumFrames(); ++k) {
      fastest = std::max(fastest, RotationDistance(t.T_world_rig[k - 1], t.T_world_rig[k]));
      largest = std::max(largest, RotationAngle(t.T_world_rig[k]));
    }
    EXPECT_LE(fastest, bound * (1.0 + 1e-12)) << "axis " << axis;
    EXPECT_GT(fastest, 0.85 * bound) << "axis " << axis;
    EXPECT_LE(largest, 0.4 + 1e-12) << "axis " << axis;
    EXPECT_GT(largest, 0.35) << "axis " << axis;
  }
  // Constraints that no phase draw meets: one clear error.
  for (const std::string& impossible :
       {std::string("rotation_step: [0.2, 0.3]"), std::string("board_cameras: [1]"),
        std::string("board_cameras: [1], boardless_cameras: [0]")}) {
    std::string text = smooth;
    if (impossible.rfind("rotation_step", 0) == 0) {
      text.replace(text.find("rotation_step: [0.01, 0.08]"), 27, impossible);
    } else {
      text.replace(text.find("board_cameras: [0], boardless_cameras: [1]"), 42, impossible);
    }
    text.replace(text.find("}\n"), 2, ", max_attempts: 3}\n");
    try {
      MakeTrajectory(Parse(SceneText(text)));
      ADD_FAILURE() << impossible;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "trajectory") << e.what();
      EXPECT_NE(std::string(e.what()).find("3 attempts"), std::string::npos) << e.what();
      const char* expected = impossible.rfind("rotation_step", 0) == 0 ? "outside rotation_step"
                             : impossible.find("boardless") != std::string::npos
                                 ? "cam0 (boardless_cameras) sees"
                                 : "cam1 sees at most 0.0%";
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      std::printf("%s -> %s\n", impossible.c_str(), e.what());
    }
  }
}

TEST_F(SceneTest, SweepHonoursPerCameraVisibility) {
  testing::WriteTextFile(dir_ + "/camchain.yaml", kBackToBack);
  // By default every camera must see a board: impossible for cam1.
  const std::string sweep =
      "trajectory: {type: sweep, num_frames: 4, pivot: [0, 0, 0.8], max_tilt: 0.3, max_roll: 0.5, "
      "min_visible_fraction: 0.8, max_attempts_per_frame: 200";
  try {
    MakeTrajectory(Parse(SceneText(sweep + "}\n")));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "trajectory");
  }
  const Trajectory t = MakeTrajectory(Parse(SceneText(sweep + ", boardless_cameras: [1]}\n")));
  EXPECT_EQ(t.NumFrames(), 4);
}

TEST_F(SceneTest, TrajectoryErrorsNameTheKey) {
  const std::string smooth = "trajectory: {type: smooth, num_frames: 10";
  ExpectError(SceneText(smooth + ", rotation_amplitude: [0.1, 0.2]}\n"),
              "trajectory.rotation_amplitude");
  ExpectError(SceneText(smooth + ", rotation_amplitude: [0.1, 0.2, 2]}\n"),
              "trajectory.rotation_amplitude[2]");
  ExpectError(SceneText(smooth + ", rotation_period: [10, 1, 10]}\n"),
              "trajectory.rotation_period[1]");
  ExpectError(SceneText(smooth + ", translation_amplitude: [-0.1, 0, 0]}\n"),
              "trajectory.translation_amplitude[0]");
  ExpectError(SceneText(smooth + ", translation_period: [10, 10, 0]}\n"),
              "trajectory.translation_period[2]");
  ExpectError(SceneText(smooth + ", max_attempts: 0}\n"), "trajectory.max_attempts");
  ExpectError(SceneText(smooth + ", max_tilt: 0.1}\n"), "trajectory.max_tilt");  // a sweep key
  ExpectError(SceneText(smooth + ", rotation_step: [0.2, 0.1]}\n"), "trajectory.rotation_step");
  ExpectError(SceneText(smooth + ", board_cameras: [2]}\n"), "trajectory.board_cameras[0]");
  ExpectError(SceneText(smooth + ", board_cameras: [0, 0]}\n"), "trajectory.board_cameras[1]");
  ExpectError(SceneText(smooth + ", board_cameras: [0.5]}\n"), "trajectory.board_cameras[0]");
  ExpectError(SceneText(smooth + ", board_cameras: 0}\n"), "trajectory.board_cameras");
  ExpectError(SceneText(smooth + ", board_cameras: [0], boardless_cameras: [0]}\n"),
              "trajectory.boardless_cameras[0]");
  ExpectError(SceneText(smooth + ", min_visible_fraction: 0}\n"),
              "trajectory.min_visible_fraction");
  ExpectError(SceneText("trajectory: {type: sweep, num_frames: 3, boardless_cameras: [-1]}\n"),
              "trajectory.boardless_cameras[0]");
  ExpectError(SceneText("trajectory: {type: smooth}\n"), "trajectory.num_frames");
}

TEST(PosesCsvTest, RejectsMalformedLines) {
  EXPECT_THROW(ParsePosesCsv("1,2,3\n", "p.csv"), InputError);
  EXPECT_THROW(ParsePosesCsv("1,0,0,0,0,0,0,2\n", "p.csv"), InputError);  // |q| != 1
  EXPECT_THROW(ParsePosesCsv("x,0,0,0,0,0,0,1\n", "p.csv"), InputError);
  EXPECT_THROW(ParsePosesCsv("# only a header\n", "p.csv"), InputError);
}

}  // namespace
}  // namespace rigcal
