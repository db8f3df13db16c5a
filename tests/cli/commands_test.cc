// The subcommands called as the binary calls them, through RunGuarded:
// exit statuses and one-line error messages.
#include "rigcal/cli/commands.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rigcal/cli/command.h"
#include "rigcal/io/camchain_yaml.h"
#include "testing/test_util.h"

namespace rigcal::cli {
namespace {

struct Outcome {
  int status;
  std::string out, err;
};

Outcome RunCommand(const std::string& name, const CommandFn& fn, std::vector<std::string> args) {
  args.insert(args.begin(), name);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int status = RunGuarded(name, fn, static_cast<int>(argv.size()), argv.data());
  Outcome o{status, ::testing::internal::GetCapturedStdout(),
            ::testing::internal::GetCapturedStderr()};
  return o;
}

int CountLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(BoardCommand, PrintsCornersOfShippedTarget) {
  const std::string path = std::string(RIGCAL_TEST_IMAGES_DIR) + "/targets/aprilgrid_6x6.yaml";
  const Outcome o = RunCommand("board", RunBoard, {path, "--corners"});
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("144 corners"), std::string::npos) << o.out;
  // Corner 24 = tag 6, k = 0 at (0, 1.3 * 0.088) = (0, 0.1144).
  EXPECT_NE(o.out.find("      24   0.000000   0.114400   0.000000"), std::string::npos) << o.out;
}

TEST(BoardCommand, BadTargetIsOneLineExit2NamingFileAndKey) {
  const std::string dir = testing::MakeTempDir("cli_board_bad");
  const std::string path = dir + "/target.yaml";
  testing::WriteTextFile(path,
                         "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSize: -0.088\n"
                         "tagSpacing: 0.3\n");
  const Outcome o = RunCommand("board", RunBoard, {path});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(CountLines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find(path), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("tagSize"), std::string::npos) << o.err;
}

TEST(InspectCommand, MissingFolderIsExit2) {
  const Outcome o = RunCommand("inspect", RunInspect, {"/nonexistent/rigcal/dataset"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(CountLines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("/nonexistent/rigcal/dataset"), std::string::npos) << o.err;
}

TEST(InspectCommand, ReportsFramesMissingInSomeCameras) {
  const std::string dir = testing::MakeTempDir("cli_inspect");
  for (const char* f : {"cam0/100.png", "cam0/200.png", "cam0/300.png", "cam1/100.png",
                        "cam1/300.png"}) {
    testing::WriteTextFile(dir + "/" + f, "");
  }
  testing::WriteTextFile(dir + "/target.yaml",
                         "target_type: 'checkerboard'\ntargetCols: 8\ntargetRows: 6\n"
                         "rowSpacingMeters: 0.04\ncolSpacingMeters: 0.04\n");
  const Outcome o = RunCommand("inspect", RunInspect, {dir});
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("200"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("checkerboard"), std::string::npos) << o.out;
}

TEST(Commands, UnknownOptionIsUsageErrorExit2) {
  const Outcome o = RunCommand("inspect", RunInspect, {"--no-such-option"});
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--help"), std::string::npos) << o.err;
}

TEST(Commands, HelpIsExit0) {
  const Outcome o = RunCommand("board", RunBoard, {"--help"});
  EXPECT_EQ(o.status, 0);
  EXPECT_NE(o.out.find("--corners"), std::string::npos) << o.out;
}

TEST(CamchainBridge, ToCameraAndBack) {
  CameraIntrinsics in;
  in.distortion_model = "equidistant";
  in.intrinsics = {380.0, 381.0, 376.0, 240.0};
  in.distortion_coeffs = {0.01, -0.002, 0.0003, -0.00004};
  in.width = 752;
  in.height = 480;
  const Camera cam = ToCamera(in, "x.yaml");
  EXPECT_EQ(cam.model_id, CameraModelId::kPinholeEquidistant);
  EXPECT_EQ(cam.params.size(), 8u);
  EXPECT_EQ(cam.params[5], -0.002);
  const CameraIntrinsics back = FromCamera(cam);
  EXPECT_EQ(back.distortion_model, "equidistant");
  EXPECT_EQ(back.intrinsics, in.intrinsics);
  EXPECT_EQ(back.distortion_coeffs, in.distortion_coeffs);
  in.intrinsics[0] = -1.0;
  EXPECT_THROW(ToCamera(in, "x.yaml"), InputError);
}

}  // namespace
}  // namespace rigcal::cli
