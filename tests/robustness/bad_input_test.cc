// `rigcal calibrate` on damaged copies of the shipped datasets (issue 10):
// every case ends in the documented exit status (README, "Exit status") with one
// error line that names the file and the fix, and nothing in OUTDIR on
// status 2; unreadable images are skipped with a warning naming them.
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rigcal/io/camchain_yaml.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "robustness_util.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using testing::AbsentOrEmpty;
using testing::CopyDataset;
using testing::Outcome;
using testing::ReadJson;
using testing::RunCalibrate;

constexpr const char* kSet = "stereo_aprilgrid";
constexpr const char* kFrame = "1403709385100000000";  // one of the set's six frames

std::string Parent(const std::string& data) { return fs::path(data).parent_path().string(); }
std::string Image(const std::string& data, int cam, const std::string& ext = ".png") {
  return data + "/cam" + std::to_string(cam) + "/" + kFrame + ext;
}

void Truncate(const std::string& path, double fraction) {
  const std::string bytes = ReadFileToString(path);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      << bytes.substr(0, static_cast<size_t>(fraction * bytes.size()));
}

// Status 2, one error line naming `file` and containing `fix`, and `out`
// (which did not exist before) not created.
void ExpectBadInput(const Outcome& r, const std::string& out, const std::string& file,
                    const std::string& fix) {
  EXPECT_EQ(r.status, 2) << r.err;
  const std::string line = r.ErrorLine();
  EXPECT_NE(line, "") << "expected exactly one error line:\n" << r.err;
  EXPECT_NE(line.find(file), std::string::npos) << line;
  EXPECT_NE(line.find(fix), std::string::npos) << line;
  EXPECT_FALSE(fs::exists(out)) << out << " was created by a run that ended in exit status 2";
}

// Status 0 and results.json's warnings name `file` with `reason`.
Json ExpectCalibratedWithWarning(const Outcome& r, const std::string& out, const std::string& file,
                                 const std::string& reason) {
  EXPECT_EQ(r.status, 0) << r.err;
  if (r.status != 0) return Json();
  const Json j = ReadJson(out + "/results.json");
  bool found = false;
  for (const auto& w : j["warnings"]) {
    const std::string text = w.get<std::string>();
    found = found || (text.find(file) != std::string::npos && text.find(reason) != std::string::npos);
  }
  EXPECT_TRUE(found) << "no warning naming " << file << " with '" << reason << "':\n"
                     << j["warnings"].dump(1);
  EXPECT_NE(r.err.find(reason), std::string::npos) << "warning not on stderr";
  return j;
}

TEST(BadInput, MissingDatasetFolder) {
  const std::string dir = testing::MakeTempDir("bad_missing");
  const Outcome r = RunCalibrate({dir + "/no_such_dataset", "--out", dir + "/out"});
  ExpectBadInput(r, dir + "/out", dir + "/no_such_dataset", "does not exist; check the path");
}

TEST(BadInput, EmptyCameraFolder) {
  const std::string data = CopyDataset(kSet, "bad_empty_cam");
  for (const auto& e : fs::directory_iterator(data + "/cam1")) fs::remove(e.path());
  const Outcome r = RunCalibrate({data, "--out", Parent(data) + "/out"});
  ExpectBadInput(r, Parent(data) + "/out", data + "/cam1", "holds no images");
}

TEST(BadInput, ZeroByteImageIsSkippedWithAWarning) {
  const std::string data = CopyDataset(kSet, "bad_zero_byte");
  std::ofstream(Image(data, 0), std::ios::trunc);
  const std::string out = Parent(data) + "/out";
  const Json j = ExpectCalibratedWithWarning(RunCalibrate({data, "--out", out}), out, Image(data, 0),
                                             "file is empty (0 bytes); replace it");
  if (!j.is_null()) {
    EXPECT_EQ(j["cameras"][0]["num_images"], 5);
  }
}

TEST(BadInput, TruncatedPngIsSkippedWithAWarning) {
  const std::string data = CopyDataset(kSet, "bad_truncated_png");
  Truncate(Image(data, 1), 0.5);
  const std::string out = Parent(data) + "/out";
  ExpectCalibratedWithWarning(RunCalibrate({data, "--out", out}), out, Image(data, 1),
                              "truncated PNG");
}

TEST(BadInput, TruncatedJpegIsSkippedWithAWarning) {
  const std::string data = CopyDataset(kSet, "bad_truncated_jpeg");
  ASSERT_TRUE(cv::imwrite(Image(data, 0, ".jpg"), cv::imread(Image(data, 0), cv::IMREAD_GRAYSCALE)));
  fs::remove(Image(data, 0));
  Truncate(Image(data, 0, ".jpg"), 0.6);
  const std::string out = Parent(data) + "/out";
  ExpectCalibratedWithWarning(RunCalibrate({data, "--out", out}), out, Image(data, 0, ".jpg"),
                              "truncated JPEG");
}

TEST(BadInput, TextFileNamedPngIsSkippedWithAWarning) {
  const std::string data = CopyDataset(kSet, "bad_text_png");
  testing::WriteTextFile(Image(data, 0), "this is not an image\n");
  const std::string out = Parent(data) + "/out";
  ExpectCalibratedWithWarning(RunCalibrate({data, "--out", out}), out, Image(data, 0),
                              "not a decodable image");
}

TEST(BadInput, ImageOfAnotherSizeIsSkippedWithAWarning) {
  const std::string data = CopyDataset(kSet, "bad_sizes");
  cv::Mat small;
  cv::resize(cv::imread(Image(data, 1), cv::IMREAD_GRAYSCALE), small, cv::Size(640, 400));
  ASSERT_TRUE(cv::imwrite(Image(data, 1), small));
  const std::string out = Parent(data) + "/out";
  const Json j = ExpectCalibratedWithWarning(RunCalibrate({data, "--out", out}), out,
                                             Image(data, 1), "wrong size 640x400");
  if (!j.is_null()) {
    EXPECT_EQ(j["cameras"][1]["num_frames_used"], 5);
  }
}

TEST(BadInput, GrayscaleAndColourImagesMixedWork) {
  const std::string data = CopyDataset(kSet, "mixed_colour");
  // cam0: one colour PNG among grey ones; cam1: every image a colour JPEG.
  cv::Mat colour;
  cv::cvtColor(cv::imread(Image(data, 0), cv::IMREAD_GRAYSCALE), colour, cv::COLOR_GRAY2BGR);
  colour.col(0).setTo(cv::Scalar(0, 0, 255));  // really colour, not three equal channels
  ASSERT_TRUE(cv::imwrite(Image(data, 0), colour));
  for (const auto& e : fs::directory_iterator(data + "/cam1")) {
    cv::cvtColor(cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE), colour, cv::COLOR_GRAY2BGR);
    fs::path jpg = e.path();
    ASSERT_TRUE(cv::imwrite(jpg.replace_extension(".jpg").string(), colour,
                            {cv::IMWRITE_JPEG_QUALITY, 98}));
    fs::remove(e.path());
  }
  const std::string out = Parent(data) + "/out";
  const Outcome r = RunCalibrate({data, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"].dump(1);
  for (int c = 0; c < 2; ++c) EXPECT_EQ(j["cameras"][c]["num_frames_used"], 6) << c;
  EXPECT_EQ(j["pairs"][0]["recommended"], "A");
}

TEST(BadInput, FramesOnlyInSomeCamerasWorkAndAreReported) {
  const std::string data = CopyDataset(kSet, "partial_frames");
  fs::remove(data + "/cam1/1403709385000000000.png");
  fs::remove(data + "/cam0/1403709385250000000.png");
  const std::string out = Parent(data) + "/out";
  const Outcome r = RunCalibrate({data, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  ASSERT_EQ(j["warnings"].size(), 1u) << j["warnings"].dump(1);
  EXPECT_EQ(j["warnings"][0],
            "2 frame(s) are missing in some cameras: 1403709385000000000 1403709385250000000");
  EXPECT_NE(r.err.find("warning: 2 frame(s) are missing in some cameras"), std::string::npos) << r.err;
  EXPECT_EQ(j["pairs"][0]["models"]["A"]["num_measurements"], 4);
}

TEST(BadInput, BoardNeverDetected) {
  const std::string data = CopyDataset(kSet, "bad_no_board");
  for (const auto& e : fs::directory_iterator(data + "/cam1")) {
    ASSERT_TRUE(cv::imwrite(e.path().string(), cv::Mat(480, 752, CV_8UC1, cv::Scalar(128))));
  }
  const std::string out = Parent(data) + "/out";
  ExpectBadInput(RunCalibrate({data, "--out", out}), out, "cam1",
                 "no board was detected in any of its 6 images; check that the target file");
}

TEST(BadInput, EveryImageOfACameraUnreadable) {
  const std::string data = CopyDataset(kSet, "bad_all_unreadable");
  for (const auto& e : fs::directory_iterator(data + "/cam1")) Truncate(e.path().string(), 0.3);
  const std::string out = Parent(data) + "/out";
  ExpectBadInput(RunCalibrate({data, "--out", out}), out, "cam1", "all 6 images were skipped");
}

// target.yaml problems: exit 2 before any work, the message names the key.
struct TargetCase {
  const char* name;
  const char* yaml;
  const char* expected;  // in the error line
};

class BadTarget : public ::testing::TestWithParam<TargetCase> {};

TEST_P(BadTarget, IsExit2NamingTheKey) {
  const TargetCase& c = GetParam();
  const std::string dir = testing::MakeTempDir(std::string("bad_target_") + c.name);
  testing::WriteTextFile(dir + "/target.yaml", c.yaml);
  const Outcome r = RunCalibrate({testing::TestImages(kSet), "--target", dir + "/target.yaml",
                                  "--out", dir + "/out"});
  ExpectBadInput(r, dir + "/out", dir + "/target.yaml", c.expected);
}

constexpr const char* kGrid = "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\n";

INSTANTIATE_TEST_SUITE_P(
    Robustness, BadTarget,
    ::testing::Values(
        TargetCase{"syntax", "target_type: 'aprilgrid'\ntagCols: [6\ntagRows: 6\n",
                   "YAML syntax error at line"},
        TargetCase{"tab", "target_type: 'aprilgrid'\n\ttagCols: 6\n", "YAML syntax error"},
        TargetCase{"unknown_key",
                   "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\n"
                   "tagSpacing: 0.3\ncodeOffset: 0\n",
                   "'codeOffset': is not a key of a target_type 'aprilgrid' board (line 6); "
                   "accepted keys:"},
        TargetCase{"negative_size",
                   "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSize: -0.088\n"
                   "tagSpacing: 0.3\n",
                   "'tagSize': is -0.088 (line 4); expected a positive number"},
        TargetCase{"negative_spacing",
                   "target_type: 'checkerboard'\ntargetCols: 8\ntargetRows: 6\n"
                   "rowSpacingMeters: 0.04\ncolSpacingMeters: -0.04\n",
                   "'colSpacingMeters': is -0.04"},
        TargetCase{"size_in_mm",
                   "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSize: 88\n"
                   "tagSpacing: 0.3\n",
                   "'tagSize': is 88 m (line 4), implausibly large for a printed board (at most "
                   "2 m accepted); lengths in target.yaml are metres: for 88 mm write 0.088"},
        TargetCase{"spacing_in_mm",
                   "target_type: 'checkerboard'\ntargetCols: 8\ntargetRows: 6\n"
                   "rowSpacingMeters: 40\ncolSpacingMeters: 40\n",
                   "'rowSpacingMeters': is 40 m (line 4), implausibly large"},
        TargetCase{"text_size", "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\n"
                                "tagSize: 88mm\ntagSpacing: 0.3\n",
                   "'tagSize': is '88mm' (line 4); expected a positive number (metres)"},
        TargetCase{"fractional_count",
                   "target_type: 'aprilgrid'\ntagCols: 6.5\ntagRows: 6\ntagSize: 0.088\n"
                   "tagSpacing: 0.3\n",
                   "'tagCols': is '6.5'"},
        TargetCase{"empty", "", "the file is empty"}),
    [](const ::testing::TestParamInfo<TargetCase>& info) { return std::string(info.param.name); });

TEST(BadInput, IntegerTagSizeInMetresIsValid) {
  // `tagSize: 1` is a plausible size (a 1 m tag) written as a YAML integer:
  // read as 1.0 m. Only sizes above 2 m are taken for a unit mistake.
  const TargetSet t = ParseTargetYaml(std::string(kGrid) + "tagSize: 1\ntagSpacing: 0.3\n", "t.yaml");
  EXPECT_EQ(t.board(0).aprilgrid().tag_size, 1.0);
  const TargetSet two = ParseTargetYaml(std::string(kGrid) + "tagSize: 2\ntagSpacing: 0.3\n", "t.yaml");
  EXPECT_EQ(two.board(0).aprilgrid().tag_size, 2.0);
  EXPECT_THROW(ParseTargetYaml(std::string(kGrid) + "tagSize: 3\ntagSpacing: 0.3\n", "t.yaml"),
               InputError);
}

TEST(BadInput, CamchainResolutionDisagreesWithTheImages) {
  const std::string dir = testing::MakeTempDir("bad_camchain_resolution");
  std::string chain = ReadFileToString(testing::TestImages(kSet) + "/groundtruth/camchain.yaml");
  const size_t at = chain.find("resolution: [752, 480]");
  ASSERT_NE(at, std::string::npos);
  chain.replace(at, 22, "resolution: [640, 480]");
  testing::WriteTextFile(dir + "/camchain.yaml", chain);
  const Outcome r = RunCalibrate({testing::TestImages(kSet), "--intrinsics", dir + "/camchain.yaml",
                                  "--out", dir + "/out"});
  ExpectBadInput(r, dir + "/out", dir + "/camchain.yaml",
                 "'cam0.resolution': is [640, 480] but cam0's images are 752x480; use the camchain "
                 "made for these images");
}

TEST(BadInput, BrokenObservationsCsv) {
  const std::string dir = testing::MakeTempDir("bad_observations");
  testing::WriteTextFile(dir + "/obs/cam0.csv",
                         "frame,board,corner_id,u,v,x,y,z,sigma_px\n1,0,0,10,20,0,0,0,0.1\n");
  testing::WriteTextFile(dir + "/obs/cam1.csv",
                         "frame,board,corner_id,u,v,x,y,z,sigma_px\n1,0,0,10,nan,0,0,0,0.1\n");
  const Outcome r = RunCalibrate({"--observations", dir + "/obs", "--target",
                                  testing::TestImages(kSet) + "/target.yaml", "--out", dir + "/out"});
  ExpectBadInput(r, dir + "/out", dir + "/obs/cam1.csv", "'line 2': v must be a finite number");
}

// A folder rigcal cannot write to: chmod 0555 when not root; as root (which
// ignores permissions) a read-only tmpfs. Skips when neither is possible.
class ReadOnlyFolder {
 public:
  explicit ReadOnlyFolder(const std::string& path) : path_(path) {
    fs::create_directories(path);
    if (geteuid() != 0) {
      ok_ = ::chmod(path.c_str(), 0555) == 0;
    } else {
      mounted_ = ::mount("tmpfs", path.c_str(), "tmpfs", MS_RDONLY, "size=16k") == 0;
      ok_ = mounted_;
    }
  }
  ~ReadOnlyFolder() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
    ::chmod(path_.c_str(), 0755);
  }
  bool ok() const { return ok_; }

 private:
  std::string path_;
  bool ok_ = false, mounted_ = false;
};

TEST(BadInput, UnwritableOutputFolder) {
  const std::string dir = testing::MakeTempDir("bad_unwritable");
  const ReadOnlyFolder read_only(dir + "/ro");
  if (!read_only.ok()) GTEST_SKIP() << "cannot make a read-only folder here";
  for (const std::string& out : {dir + "/ro", dir + "/ro/sub"}) {
    const Outcome r = RunCalibrate({testing::TestImages(kSet), "--out", out});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.ErrorLine().find(out), std::string::npos) << r.err;
    EXPECT_NE(r.ErrorLine().find("writable"), std::string::npos) << r.err;
    EXPECT_TRUE(AbsentOrEmpty(out)) << out;
  }
}

TEST(BadInput, OutputPathIsADevice) {
  const Outcome r = RunCalibrate({testing::TestImages(kSet), "--out", "/dev/full"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.ErrorLine().find("/dev/full: '--out': cannot create the output folder"),
            std::string::npos)
      << r.err;
}

TEST(BadInput, FailedRunLeavesAnEarlierOutputFolderAsItWas) {
  const std::string data = CopyDataset(kSet, "bad_rerun");
  const std::string out = Parent(data) + "/out";
  ASSERT_EQ(RunCalibrate({data, "--out", out}).status, 0);
  const auto before = testing::Snapshot(out);
  ASSERT_EQ(before.count("results.json"), 1u);
  for (const auto& e : fs::directory_iterator(data + "/cam1")) {
    ASSERT_TRUE(cv::imwrite(e.path().string(), cv::Mat(480, 752, CV_8UC1, cv::Scalar(128))));
  }
  EXPECT_EQ(RunCalibrate({data, "--out", out}).status, 2);
  EXPECT_TRUE(testing::Snapshot(out) == before) << "the earlier outputs changed";
}

}  // namespace
}  // namespace rigcal
