// Scale (issue 16): what keeps `rigcal calibrate` linear in the frames, checked for its
// results (the times are measured by tools/bench/bench_scale, not here).
//   - Model C's frame budget: frames spread over the accumulated rotation, reported;
//   - the intrinsics' marginal covariance from the sparse Jacobian;
//   - the same report for any thread count;
//   - a target that is not the printed board fails after a few images, with what they show.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <ceres/crs_matrix.h>
#include <gtest/gtest.h>

#include "rigcal/calibration/calibrate.h"
#include "rigcal/cli/detect_command.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/pose/board_odometry.h"
#include "rigcal/estimation/marginal_covariance.h"
#include "rigcal/render/observe.h"
#include "rigcal/render/scene.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/random.h"
#include "rigcal/util/option_names.h"
#include "robustness_util.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
constexpr double kRadToDeg = 180.0 / M_PI;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Rigid3 RotationAbout(const Eigen::Vector3d& axis, double angle) {
  Rigid3 t;
  t.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
  return t;
}

// A rig turning at a constant rate, still for a stretch in the middle.
TEST(FrameBudget, SpreadsFramesOverTheRotation) {
  std::vector<Rigid3> poses;
  double angle = 0.0;
  for (int i = 0; i < 300; ++i) {
    if (i < 100 || i >= 200) angle += 0.01;  // frames 100..199: still
    poses.push_back(RotationAbout({0.2, 1.0, 0.1}, angle));
  }
  const std::vector<int> kept = SelectFramesByRotation(poses, {}, 40);
  ASSERT_LE(kept.size(), 40u);
  ASSERT_GE(kept.size(), 38u);
  EXPECT_EQ(kept.front(), 0);
  EXPECT_EQ(kept.back(), 299);
  int still = 0;
  for (size_t i = 0; i < kept.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(kept[i - 1], kept[i]);
    }
    still += kept[i] > 100 && kept[i] < 200;
  }
  EXPECT_LE(still, 1);  // the still stretch adds no rotation: one slot at most
  // Between kept frames, about the same rotation (2.0 rad over 39 gaps).
  for (size_t i = 1; i + 1 < kept.size(); ++i) {
    const double gap = RotationAngle(poses[kept[i - 1]].Inverse() * poses[kept[i]]);
    EXPECT_NEAR(gap, 2.0 / 39, 0.015) << "between kept frames " << kept[i - 1] << " and "
                                      << kept[i];
  }
  EXPECT_EQ(SelectFramesByRotation(poses, {}, 0).size(), 300u);
  EXPECT_EQ(SelectFramesByRotation(poses, {}, 300).size(), 300u);
}

// The Schur complement from the sparse Jacobian equals the dense inverse of J^T J's block.
TEST(MarginalCovariance, MatchesTheDenseInverse) {
  Random rng(16);
  const int f = 8, b = 6, blocks = 12, rows_per_block = 20;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(blocks * rows_per_block, f + b * blocks);
  ceres::CRSMatrix crs;
  crs.num_rows = static_cast<int>(dense.rows());
  crs.num_cols = static_cast<int>(dense.cols());
  crs.rows.push_back(0);
  for (int r = 0; r < crs.num_rows; ++r) {
    const int k = r / rows_per_block;
    for (int c = 0; c < crs.num_cols; ++c) {
      if (c >= f && (c - f) / b != k) continue;
      dense(r, c) = rng.Normal(c < f ? 10.0 : 1.0);
      crs.cols.push_back(c);
      crs.values.push_back(dense(r, c));
    }
    crs.rows.push_back(static_cast<int>(crs.cols.size()));
  }
  Eigen::MatrixXd cov;
  ASSERT_TRUE(internal::MarginalCovarianceOfFirstBlock(crs, f, b, &cov));
  const Eigen::MatrixXd expected = (dense.transpose() * dense).inverse().topLeftCorner(f, f);
  EXPECT_LT((cov - expected).norm(), 1e-10 * expected.norm());

  // A parameter no row depends on: singular, no covariance.
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) {
      if (crs.cols[i] == 3) crs.values[i] = 0.0;
    }
  }
  EXPECT_FALSE(internal::MarginalCovarianceOfFirstBlock(crs, f, b, &cov));
}

// 200 frames of the bench's smooth stereo video, observed with 0.2 px noise.
struct LongSequence {
  Scene scene;
  std::vector<CameraObservations> cameras;
};

const LongSequence& Sequence() {
  static const LongSequence* sequence = [] {
    auto* s = new LongSequence;
    s->scene = ReadSceneYaml(std::string(RIGCAL_SOURCE_DIR) + "/tools/bench/scenes/scale_stereo.yaml");
    Trajectory t = MakeTrajectory(s->scene);
    t.timestamps_ns.resize(200);
    t.T_world_rig.resize(200);
    s->cameras = ObserveScene(s->scene, t, 0.2, 1601);
    return s;
  }();
  return *sequence;
}

CalibrationReport CalibrateSequence(int threads) {
  const LongSequence& s = Sequence();
  CalibrationInput input;
  input.dataset = "long sequence";
  input.targets = s.scene.targets;
  input.cameras = s.cameras;
  CalibrateOptions options;
  options.intrinsics = s.scene.camchain;
  options.num_threads = threads;
  return Calibrate(input, options);
}

// Model C keeps 100 of the 200 frames, says so, and stays accurate; every model's estimate
// and covariance are the same bits on one thread and on two.
TEST(LongSequence, ModelCBudgetAndThreadCount) {
  const CalibrationReport one = CalibrateSequence(1);
  const CalibrationReport two = CalibrateSequence(2);
  ASSERT_EQ(one.pairs.size(), 1u);
  const Rigid3 truth = Sequence().scene.T_cam_rig[1].Inverse();  // T_cam0_cam1
  const PairReport& p = one.pairs[0];
  ASSERT_EQ(p.recommended, ExtrinsicModel::kA);
  const ModelReport* a = p.Model(ExtrinsicModel::kA);
  EXPECT_LT(1e3 * (a->estimate.T_a_b.translation - truth.translation).norm(), 0.3);
  const ModelReport* c = p.Model(ExtrinsicModel::kC);
  ASSERT_EQ(c->status, ModelStatus::kOk) << c->reason;
  EXPECT_EQ(c->frames_available, 200);
  EXPECT_EQ(c->frames_used, 100);
  EXPECT_EQ(c->num_measurements, 99);
  EXPECT_TRUE(Contains(c->frame_selection, "100 of 200 frames")) << c->frame_selection;
  // The budget's option, named as the caller names it (the CLI: --model-c-max-frames).
  EXPECT_TRUE(Contains(c->frame_selection, OptionName("BoardOdometryOptions::max_frames") + " 100"))
      << c->frame_selection;
  const double c_err_mm = 1e3 * (c->estimate.T_a_b.translation - truth.translation).norm();
  const double c_sigma_mm = 1e3 * std::sqrt(c->estimate.cov.bottomRightCorner<3, 3>().trace());
  EXPECT_LT(c_err_mm, 4.0 * c_sigma_mm);
  EXPECT_LT(c_sigma_mm, 5.0);
  EXPECT_LT(kRadToDeg * RotationAngle(c->estimate.T_a_b.Inverse() * truth), 0.1);

  for (size_t m = 0; m < p.models.size(); ++m) {
    const ModelReport& x = p.models[m];
    const ModelReport& y = two.pairs[0].models[m];
    ASSERT_EQ(x.status, y.status) << ExtrinsicModelName(x.model);
    if (x.status != ModelStatus::kOk) continue;
    EXPECT_EQ(x.estimate.T_a_b.translation, y.estimate.T_a_b.translation) << ExtrinsicModelName(x.model);
    EXPECT_EQ(x.estimate.T_a_b.rotation.coeffs(), y.estimate.T_a_b.rotation.coeffs()) << ExtrinsicModelName(x.model);
    EXPECT_EQ(x.estimate.cov, y.estimate.cov) << ExtrinsicModelName(x.model);
  }
  for (size_t i = 0; i < one.cameras.size(); ++i) {
    EXPECT_EQ(one.cameras[i].reprojection_rms_px, two.cameras[i].reprojection_rms_px);
  }
}

// Issue 18: the memory of every stage is linear in the frames. 2,000 frames of the video
// (400,000 corners), intrinsics given, in a child process: its peak RSS stays under 1 GB
// (bench_scale measures 730 MB; before issue 16, 200 frames took 330 MB and 1,416 frames
// 3.2 GB before they finished).
TEST(LongSequence, TwoThousandFramesStayUnderOneGigabyte) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine make RSS meaningless";
#endif
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    int code = 2;
    try {
      const Scene scene = ReadSceneYaml(std::string(RIGCAL_SOURCE_DIR) +
                                        "/tools/bench/scenes/scale_stereo.yaml");
      const Trajectory trajectory = MakeTrajectory(scene);
      CalibrationInput input;
      input.targets = scene.targets;
      input.cameras = ObserveScene(scene, trajectory, 0.2, 1601);
      CalibrateOptions options;
      options.intrinsics = scene.camchain;
      const CalibrationReport report = Calibrate(input, options);
      rusage usage{};
      getrusage(RUSAGE_SELF, &usage);
      std::fprintf(stderr, "2000 frames: peak RSS %.0f MB, recommended %s\n",
                   usage.ru_maxrss / 1024.0,
                   report.pairs[0].recommended ? ExtrinsicModelName(*report.pairs[0].recommended) : "none");
      code = trajectory.NumFrames() == 2000 && report.pairs[0].recommended == ExtrinsicModel::kA
                 ? (usage.ru_maxrss < 1024L * 1024L ? 0 : 1)
                 : 3;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
    }
    std::fflush(stderr);
    _exit(code);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: peak RSS over 1 GB; 2: an exception; 3: not calibrated";
}

// The stereo AprilGrid set with `target_text` as its target.yaml, run through calibrate and
// detect: both must stop with exit 2 after the sample images and write nothing. Returns the
// dataset folder and the two error lines.
struct WrongTargetRun {
  std::string data, out;
  std::vector<std::string> lines;  // calibrate's, detect's
};
WrongTargetRun RunWithTarget(const std::string& name, const std::string& target_text) {
  WrongTargetRun run;
  run.data = testing::CopyDataset("stereo_aprilgrid", name);
  testing::WriteTextFile(run.data + "/target.yaml", target_text);
  run.out = fs::path(run.data).parent_path().string() + "/out";
  for (const bool detect : {false, true}) {
    const testing::Outcome r =
        detect ? testing::RunCommand("detect", cli::RunDetect, {run.data, "--out", run.out + "_obs"})
               : testing::RunCalibrate({run.data, "--out", run.out});
    EXPECT_EQ(r.status, 2) << r.err;
    run.lines.push_back(r.ErrorLine());
  }
  EXPECT_FALSE(fs::exists(run.out));
  return run;
}

// A checkerboard target on AprilGrid images: exit 2 after the sample images, naming the
// target file, its target_type and what the images show (calibrate and detect).
TEST(WrongTarget, FailsAfterASampleOfImages) {
  const WrongTargetRun run = RunWithTarget(
      "scale_wrong_target", "target_type: 'checkerboard'\ntargetCols: 9\ntargetRows: 6\n"
                            "rowSpacingMeters: 0.04\ncolSpacingMeters: 0.04\n");
  for (const std::string& line : run.lines) {
    EXPECT_TRUE(Contains(line, run.data + "/target.yaml")) << line;
    EXPECT_TRUE(Contains(line, "'target_type'")) << line;
    EXPECT_TRUE(Contains(line, "a 9x6 checkerboard")) << line;
    EXPECT_TRUE(Contains(line, "AprilTag tag36h11 markers")) << line;
    EXPECT_TRUE(Contains(line, "rigcal board")) << line;
  }
  // The right target on the same images passes the probe (and calibrates).
  const std::string good = testing::CopyDataset("stereo_aprilgrid", "scale_right_target");
  EXPECT_EQ(testing::RunCalibrate({good, "--out", run.out}).status, 0);
}

// Kalibr's 2-bit-border AprilGrid described with stock 1-bit tags: the probe finds the grid
// with the other border and says which setting fixes the file; --tag-border 2 on calibrate
// overrides the file and calibrates.
TEST(WrongTarget, NamesTheTagBorderThatFindsTheGrid) {
  const WrongTargetRun run = RunWithTarget(
      "scale_wrong_border", "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\n"
                            "tagSpacing: 0.3\ntagBorderBits: 1\n");
  for (const std::string& line : run.lines) {
    EXPECT_TRUE(Contains(line, run.data + "/target.yaml: 'tagBorderBits'")) << line;
    EXPECT_TRUE(Contains(line, "describes an AprilGrid with 1-bit tag borders, but none of 8 "
                               "sample images")) << line;
    EXPECT_TRUE(Contains(line, "they show the AprilGrid with 2-bit tag borders in 8 of 8 images"))
        << line;
    EXPECT_TRUE(Contains(line, "set tagBorderBits: 2 in the target file (or pass --tag-border 2)"))
        << line;
  }
  const testing::Outcome fixed =
      testing::RunCalibrate({run.data, "--out", run.out, "--tag-border", "2"});
  EXPECT_EQ(fixed.status, 0) << fixed.err;
}

}  // namespace
}  // namespace rigcal
