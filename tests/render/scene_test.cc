#include "rigcal/render/scene.h"

#include <gtest/gtest.h>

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

TEST(PosesCsvTest, RejectsMalformedLines) {
  EXPECT_THROW(ParsePosesCsv("1,2,3\n", "p.csv"), InputError);
  EXPECT_THROW(ParsePosesCsv("1,0,0,0,0,0,0,2\n", "p.csv"), InputError);  // |q| != 1
  EXPECT_THROW(ParsePosesCsv("x,0,0,0,0,0,0,1\n", "p.csv"), InputError);
  EXPECT_THROW(ParsePosesCsv("# only a header\n", "p.csv"), InputError);
}

}  // namespace
}  // namespace rigcal
