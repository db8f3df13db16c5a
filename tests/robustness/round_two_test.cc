// Robustness, round two (issue 18): each case reproduces a defect found by trying rigcal as
// a new user and as an attacker would, on copies of test_images/stereo_aprilgrid, and
// checks the documented outcome: exit 3 with the diagnosis pages where the data cannot
// be calibrated (never exit 1), exit 2 with one line naming the file, the field and the fix
// for bad input.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "rigcal/cli/detect_command.h"
#include "rigcal/detection/board_detector.h"
#include "rigcal/io/observation_io.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "robustness_util.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using testing::CopyDataset;
using testing::Outcome;
using testing::ReadJson;
using testing::RunCalibrate;

constexpr const char* kSet = "stereo_aprilgrid";

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Exit 3, results.json and report.html written, no calibration file (an earlier run's
// camchain.yaml removed), and no "internal error".
void ExpectRefused(const Outcome& r, const std::string& out) {
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_FALSE(Contains(r.err, "internal error")) << r.err;
  EXPECT_TRUE(fs::exists(out + "/results.json"));
  EXPECT_TRUE(fs::exists(out + "/report.html"));
  EXPECT_FALSE(fs::exists(out + "/camchain.yaml"));
  EXPECT_FALSE(fs::exists(out + "/stereo_cam0_cam1.yaml"));
}

// Exit 2 with one error line naming `file` (a part of it) and containing `fix`.
void ExpectBadInput(const Outcome& r, const std::string& file, const std::string& fix) {
  EXPECT_EQ(r.status, 2) << r.err;
  const std::string line = r.ErrorLine();
  EXPECT_TRUE(Contains(line, file)) << r.err;
  EXPECT_TRUE(Contains(line, fix)) << r.err;
}

// An earlier successful run's files in `out`, which a refused run must not leave behind.
void FakeEarlierRun(const std::string& out) {
  for (const char* f : {"camchain.yaml", "stereo_cam0_cam1.yaml"}) {
    testing::WriteTextFile(out + "/" + f, "earlier run\n");
  }
}

// The shipped set's detections as observation CSVs in `dir`.
std::string Observations(const std::string& name) {
  const std::string dir = testing::MakeTempDir(name) + "/obs";
  const Outcome r = testing::RunCommand("detect", cli::RunDetect,
                                        {testing::TestImages(kSet), "--out", dir});
  EXPECT_EQ(r.status, 0) << r.err;
  return dir;
}

std::string WithTarget(const std::string& data, const std::string& key, const std::string& value) {
  std::string text = ReadFileToString(data + "/target.yaml");
  const size_t at = text.find(key + ":");
  const size_t end = text.find('\n', at);
  text.replace(at, end - at, key + ": " + value);
  testing::WriteTextFile(data + "/target.yaml", text);
  return data + "/target.yaml";
}

// Defect 1: a camera whose intrinsics cannot be calibrated was an internal error on the
// exit-3 path. Its frames but two replaced by flat grey images.
TEST(RoundTwo, CameraWithTwoBoardFramesIsExit3) {
  const std::string data = CopyDataset(kSet, "r2_two_frames");
  std::vector<fs::path> images;
  for (const auto& e : fs::directory_iterator(data + "/cam1")) images.push_back(e.path());
  std::sort(images.begin(), images.end());
  for (size_t i = 2; i < images.size(); ++i) {
    cv::Mat grey = cv::imread(images[i].string(), cv::IMREAD_GRAYSCALE);
    grey.setTo(128);
    ASSERT_TRUE(cv::imwrite(images[i].string(), grey));
  }
  const std::string out = fs::path(data).parent_path().string() + "/out";
  FakeEarlierRun(out);
  const Outcome r = RunCalibrate({data, "--out", out});
  ExpectRefused(r, out);
  EXPECT_TRUE(Contains(r.err, "cam1's intrinsics calibration failed")) << r.err;
  EXPECT_EQ(ReadJson(out + "/results.json")["cameras"][1]["intrinsics_status"], "failed");
}

// Defect 1: a tagSpacing ten times the tag size detects tags but no board geometry fits.
TEST(RoundTwo, WrongTagSpacingIsExit3) {
  const std::string data = CopyDataset(kSet, "r2_spacing_10");
  WithTarget(data, "tagSpacing", "10");
  const std::string out = fs::path(data).parent_path().string() + "/out";
  FakeEarlierRun(out);
  ExpectRefused(RunCalibrate({data, "--out", out}), out);
}

// Defects 1 and 10: implausible target numbers are bad input, named with the fix.
TEST(RoundTwo, ImplausibleTargetNumbersAreExit2) {
  const std::string data = CopyDataset(kSet, "r2_target_numbers");
  const std::string out = fs::path(data).parent_path().string() + "/out";
  const std::string target = WithTarget(data, "tagSpacing", "1e300");
  ExpectBadInput(RunCalibrate({data, "--out", out}), "tagSpacing", "ratio of tagSize");
  WithTarget(data, "tagSpacing", "0.3");
  for (const char* size : {"1e-20", "1e-9"}) {
    WithTarget(data, "tagSize", size);
    ExpectBadInput(RunCalibrate({data, "--out", out}), "tagSize", "for 88 mm write 0.088");
  }
  EXPECT_FALSE(fs::exists(out));
}

// Defect 1: one observation row with u = 1e300.
TEST(RoundTwo, ObservationOutsideTheImageIsNamed) {
  const std::string obs = Observations("r2_u_1e300");
  CameraObservations cam1 = ReadObservationsCsv(obs + "/cam1.csv");
  cam1.frames[2].result.boards[0].corners[5].pixel.x() = 1e300;
  WriteObservationsCsv(obs + "/cam1.csv", cam1);
  const Outcome r = RunCalibrate({"--observations", obs, "--target",
                                  testing::TestImages(kSet) + "/target.yaml", "--out",
                                  obs + "/../out"});
  ExpectBadInput(r, "cam1.csv", "lies outside the 752x480 image");
}

// Defect 1: every board coordinate 0 (a detector that does not know the board).
TEST(RoundTwo, ObservationsOfAnotherBoardAreExit2) {
  const std::string obs = Observations("r2_coords_zero");
  CameraObservations cam0 = ReadObservationsCsv(obs + "/cam0.csv");
  for (FrameObservations& f : cam0.frames) {
    for (BoardObservation& b : f.result.boards) {
      for (CornerObservation& c : b.corners) c.point_in_board.setZero();
    }
  }
  WriteObservationsCsv(obs + "/cam0.csv", cam0);
  const Outcome r = RunCalibrate({"--observations", obs, "--target",
                                  testing::TestImages(kSet) + "/target.yaml", "--out",
                                  obs + "/../out"});
  ExpectBadInput(r, "cam0.csv", "rows disagree with the target's board geometry");
}

// Defect 10: one row whose board coordinate is 123 m is dropped and named, not allowed to
// spoil the camera.
TEST(RoundTwo, OneWrongBoardCoordinateIsDroppedAndNamed) {
  const std::string obs = Observations("r2_x_123");
  CameraObservations cam0 = ReadObservationsCsv(obs + "/cam0.csv");
  cam0.frames[1].result.boards[0].corners[3].point_in_board.x() = 123.0;
  WriteObservationsCsv(obs + "/cam0.csv", cam0);
  const std::string out = obs + "/../out";
  const Outcome r = RunCalibrate({"--observations", obs, "--target",
                                  testing::TestImages(kSet) + "/target.yaml", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  bool named = false;
  for (const Json& w : j["warnings"]) {
    named |= Contains(w.get<std::string>(), "cam0.csv: dropped 1 of") &&
             Contains(w.get<std::string>(), "at (123,");
  }
  EXPECT_TRUE(named) << j["warnings"].dump(1);
  EXPECT_EQ(j["cameras"][0]["intrinsics_status"], "ok");
}

// Defect 2: an observation CSV without `# image_size:`.
TEST(RoundTwo, ObservationsWithoutImageSize) {
  const std::string obs = Observations("r2_no_size");
  std::string text = ReadFileToString(obs + "/cam0.csv");
  const size_t at = text.find("# image_size:");
  text.erase(at, text.find('\n', at) + 1 - at);
  testing::WriteTextFile(obs + "/cam0.csv", text);
  const std::string target = testing::TestImages(kSet) + "/target.yaml";
  const Outcome r =
      RunCalibrate({"--observations", obs, "--target", target, "--out", obs + "/../out"});
  ExpectBadInput(r, "cam0.csv", "add the line '# image_size: WIDTH HEIGHT'");
  // With --intrinsics the size comes from the camchain.
  const Outcome ok = RunCalibrate({"--observations", obs, "--target", target, "--intrinsics",
                                   testing::TestImages(kSet) + "/groundtruth/camchain.yaml",
                                   "--out", obs + "/../out2"});
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// Defect 3: parsing was quadratic in the rows of one frame (1e6 rows did not finish in
// 280 s). 300,000 rows of one board in one frame parse in well under a second when linear.
TEST(RoundTwo, ObservationCsvParsingIsLinearInTheRowsOfAFrame) {
  std::string csv = "# image_size: 752 480\nframe,board,corner_id,u,v,x,y,z,sigma_px\n";
  const int n = 300000;
  csv.reserve(static_cast<size_t>(n) * 40);
  for (int i = 0; i < n; ++i) {
    csv += "1,0," + std::to_string(i) + ",10.5,20.25,0.1,0.2,0,0.05\n";
  }
  const CameraObservations cam = ParseObservationsCsv(csv, "big.csv", "cam0");
  ASSERT_EQ(cam.frames.size(), 1u);
  EXPECT_EQ(cam.frames[0].result.boards[0].corners.size(), static_cast<size_t>(n));
  // A repeated corner is still found, and named by its line.
  csv += "1,0,17,10.5,20.25,0.1,0.2,0,0.05\n";
  try {
    ParseObservationsCsv(csv, "big.csv", "cam0");
    ADD_FAILURE() << "the repeated corner was not found";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), "line " + std::to_string(n + 3))) << e.what();
    EXPECT_TRUE(Contains(e.what(), "corner 17 of board 0 repeated")) << e.what();
  }
}

// Defect 5: a small PNG that claims 20000 x 20000 pixels is refused from its header, before
// any decoding, and named; --max-image-pixels raises the limit.
TEST(RoundTwo, HugeImageIsRefusedBeforeDecoding) {
  const std::string data = CopyDataset(kSet, "r2_huge_image");
  const cv::Mat huge(20000, 20000, CV_8UC1, cv::Scalar(200));
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", huge, png, {cv::IMWRITE_PNG_COMPRESSION, 9}));
  EXPECT_LT(png.size(), 2000000u);
  long long w = 0, h = 0;
  ASSERT_TRUE(ImageHeaderSize(png, &w, &h));
  EXPECT_EQ(w, 20000);
  EXPECT_EQ(h, 20000);
  cv::Mat gray;
  std::string problem;
  EXPECT_FALSE(DecodeGrayImage(png, &gray, &problem));
  EXPECT_TRUE(Contains(problem, "20000x20000 pixels, above the limit of 50000000")) << problem;
  const std::string path = data + "/cam0/1403709385100000000.png";
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  const std::string out = fs::path(data).parent_path().string() + "/out";
  const Outcome r = RunCalibrate({data, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(Contains(r.err, "20000x20000 pixels, above the limit")) << r.err;
  // The limit is a flag.
  const Outcome bad = RunCalibrate({data, "--max-image-pixels", "0", "--out", out + "2"});
  ExpectBadInput(bad, "--max-image-pixels", "must be > 0");
}

// Headers of the other formats are read too (the limit applies before decoding).
TEST(RoundTwo, ImageHeaderSizeOfEveryFormat) {
  const cv::Mat img(37, 53, CV_8UC1, cv::Scalar(90));
  for (const char* ext : {".png", ".jpg", ".bmp", ".pgm", ".tiff"}) {
    std::vector<uchar> bytes;
    ASSERT_TRUE(cv::imencode(ext, img, bytes)) << ext;
    long long w = 0, h = 0;
    ASSERT_TRUE(ImageHeaderSize(bytes, &w, &h)) << ext;
    EXPECT_EQ(w, 53) << ext;
    EXPECT_EQ(h, 37) << ext;
    std::string problem;
    cv::Mat gray;
    EXPECT_FALSE(DecodeGrayImage(bytes, &gray, &problem, 53 * 37 - 1)) << ext;
    EXPECT_TRUE(DecodeGrayImage(bytes, &gray, &problem, 53 * 37)) << ext << ": " << problem;
  }
}

// Defect 6: 12-bit data in 16-bit PNGs (machine-vision cameras) was divided by 256, leaving
// a black image in which no board is found.
TEST(RoundTwo, TwelveBitPngsAreScaledByTheirBitDepth) {
  const std::string data = CopyDataset(kSet, "r2_12bit");
  for (const char* cam : {"cam0", "cam1"}) {
    for (const auto& e : fs::directory_iterator(data + "/" + cam)) {
      const cv::Mat eight = cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE);
      cv::Mat twelve;
      eight.convertTo(twelve, CV_16U, 4095.0 / 255.0);
      ASSERT_TRUE(cv::imwrite(e.path().string(), twelve));
    }
  }
  cv::Mat gray;
  std::string problem;
  const std::string first = data + "/cam0/1403709385100000000.png";
  ASSERT_TRUE(ReadGrayImage(first, &gray, &problem)) << problem;
  double max_value = 0;
  cv::minMaxLoc(gray, nullptr, &max_value);
  EXPECT_GT(max_value, 200.0);  // 4095 -> 255, not 15
  const std::string out = fs::path(data).parent_path().string() + "/out";
  const Outcome r = RunCalibrate({data, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadJson(out + "/results.json")["pairs"][0]["recommended"], "A");
}

// Defect 9: results depended on OUTDIR's name and state and on --threads (Ceres ordered
// parameter blocks, and ceres::Covariance its columns, by memory address). Three runs of the
// binary: --threads 1 into a new short-named folder, --threads 2 into a long-named one, and
// --threads 2 into a folder that holds an earlier run's outputs and a file of the user's.
TEST(RoundTwo, OutputsAreByteIdenticalWhateverOutdirAndThreads) {
  const std::string base = testing::MakeTempDir("r2_determinism");
  const std::string outs[3] = {base + "/a", base + "/a_much_longer_folder_name_than_the_first",
                               base + "/existing"};
  testing::WriteTextFile(outs[2] + "/notes.txt", "mine\n");
  testing::WriteTextFile(outs[2] + "/camchain.yaml", "earlier run\n");
  const char* threads[3] = {"1", "2", "2"};
  for (int i = 0; i < 3; ++i) {
    const std::string command = "'" + std::string(RIGCAL_BINARY_DIR) + "/rigcal' calibrate '" +
                                testing::TestImages(kSet) + "' --threads " + threads[i] +
                                " --out '" + outs[i] + "' > /dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  const auto without_times = [](std::string html) {
    const size_t at = html.find("<p>Times:");
    if (at != std::string::npos) html.erase(at, html.find("</p>", at) - at);
    return html;
  };
  // results.json: all but the record of the command line and the thread count.
  for (const char* f : {"results.json", "camchain.yaml", "stereo_cam0_cam1.yaml", "report.html"}) {
    std::string first = ReadFileToString(outs[0] + "/" + f);
    if (std::string(f) == "report.html") first = without_times(first);
    if (std::string(f) == "results.json") first = testing::WithoutRunRecord(first);
    for (int i = 1; i < 3; ++i) {
      std::string other = ReadFileToString(outs[i] + "/" + f);
      if (std::string(f) == "report.html") other = without_times(other);
      if (std::string(f) == "results.json") other = testing::WithoutRunRecord(other);
      EXPECT_TRUE(first == other) << f << " of run " << i << " differs from run 0";
    }
  }
}

// Runs `rigcal calibrate ARGS` as a child process with TMPDIR=`tmpdir`; after
// `delay_ms` (if >= 0) sends it `sig`. Returns the exit status (128 + signal when killed
// by one it handles).
int RunBinary(const std::vector<std::string>& args, const std::string& tmpdir, int delay_ms,
              int sig) {
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("TMPDIR", tmpdir.c_str(), 1);
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    std::vector<std::string> all = {std::string(RIGCAL_BINARY_DIR) + "/rigcal", "calibrate"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (delay_ms >= 0) {
    usleep(static_cast<useconds_t>(delay_ms) * 1000);
    kill(pid, sig);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 256 + WTERMSIG(status) : -1;
}

// Which run wrote `out`: "stereo_aprilgrid", "stereo_checkerboard", or "mixed: ..." when the
// files disagree (or "incomplete").
std::string OutputSetOwner(const std::string& out) {
  std::set<std::string> owners;
  // Each file's mark of its run: the dataset path, or the image size (752 x 480 AprilGrid
  // set, 640 x 480 checkerboard set).
  const std::vector<std::array<std::string, 3>> marks = {
      {"results.json", "/stereo_aprilgrid", "/stereo_checkerboard"},
      {"report.html", "/stereo_aprilgrid", "/stereo_checkerboard"},
      {"camchain.yaml", "[752, 480]", "[640, 480]"},
      {"stereo_cam0_cam1.yaml", "image_width: 752", "image_width: 640"}};
  for (const auto& [f, april_mark, checker_mark] : marks) {
    if (!fs::exists(out + "/" + f)) return "incomplete: no " + f;
    const std::string text = ReadFileToString(out + "/" + f);
    const bool april = Contains(text, april_mark);
    const bool checker = Contains(text, checker_mark);
    if (april == checker) return "unclear: " + f;
    owners.insert(april ? "stereo_aprilgrid" : "stereo_checkerboard");
  }
  return owners.size() == 1 ? *owners.begin() : "mixed";
}

// Defect 4: interrupting a run at any moment leaves OUTDIR with the earlier run's set or
// the new one, complete, and no temporary anywhere (OUTDIR, beside it, $TMPDIR).
TEST(RoundTwo, OutputSetIsAllOrNothingWhenInterrupted) {
  const std::string base = testing::MakeTempDir("r2_interrupt");
  const std::string out = base + "/out", tmp = base + "/tmp";
  fs::create_directories(tmp);
  testing::WriteTextFile(out + "/notes.txt", "mine\n");
  struct stat before, after;
  ASSERT_EQ(::stat(out.c_str(), &before), 0);
  ASSERT_EQ(RunBinary({testing::TestImages(kSet), "--out", out}, tmp, -1, 0), 0);
  ASSERT_EQ(OutputSetOwner(out), "stereo_aprilgrid");
  ASSERT_EQ(::stat(out.c_str(), &after), 0);
  EXPECT_NE(before.st_ino, after.st_ino) << "the set was written file by file, not swapped in";
  int interrupted = 0, finished = 0;
  const std::string other = testing::TestImages("stereo_checkerboard");
  for (int delay = 0; delay <= 800; delay += 25) {
    const int sig = delay % 50 == 0 ? SIGINT : SIGTERM;
    const int status = RunBinary({other, "--out", out}, tmp, delay, sig);
    if (status == 0) {
      ++finished;
    } else {
      // 128 + sig from rigcal's handler; 256 + sig when the signal came before the process
      // reached rigcal's code (the default action, nothing started).
      EXPECT_TRUE(status == 128 + sig || status == 256 + sig)
          << "status " << status << " after a signal at " << delay << " ms";
      interrupted += status == 128 + sig;
    }
    const std::string owner = OutputSetOwner(out);
    EXPECT_TRUE(owner == "stereo_aprilgrid" || owner == "stereo_checkerboard")
        << owner << " after a signal at " << delay << " ms";
    EXPECT_TRUE(fs::exists(out + "/notes.txt"));
    for (const auto& e : fs::directory_iterator(out)) {
      EXPECT_FALSE(Contains(e.path().filename().string(), ".tmp.")) << e.path();
    }
    for (const auto& e : fs::directory_iterator(base)) {
      EXPECT_FALSE(Contains(e.path().filename().string(), ".rigcal-")) << e.path();
    }
    EXPECT_TRUE(fs::is_empty(tmp)) << "temporaries left in $TMPDIR at " << delay << " ms";
    // Back to the first set for the next round.
    if (OutputSetOwner(out) != "stereo_aprilgrid") {
      ASSERT_EQ(RunBinary({testing::TestImages(kSet), "--out", out}, tmp, -1, 0), 0);
    }
  }
  // How many runs end before their signal depends on the machine's load; enough of them
  // must have been interrupted inside rigcal for the test to mean something.
  EXPECT_GE(interrupted, 5);
  std::printf("interrupted %d runs, %d finished first\n", interrupted, finished);
}

// Defect 4: two runs into one OUTDIR: the second stops at once, naming the first.
TEST(RoundTwo, SecondRunIntoALockedOutdirIsExit2) {
  const std::string out = testing::MakeTempDir("r2_locked") + "/out";
  fs::create_directories(out);
  const int fd = ::open(out.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const Outcome r = RunCalibrate({testing::TestImages(kSet), "--out", out});
  ::close(fd);
  ExpectBadInput(r, "--out", "is in use by another rigcal run (pid " + std::to_string(getpid()));
  EXPECT_TRUE(fs::is_empty(out));
  // Released: the run goes through.
  EXPECT_EQ(RunCalibrate({testing::TestImages(kSet), "--out", out}).status, 0);
}

// Found by fuzz_calibrate: a frame id with bytes that are not UTF-8 (file names and CSVs
// may hold any bytes) made results.json's serialiser throw: an internal error.
TEST(RoundTwo, FrameIdsThatAreNotUtf8AreWritten) {
  const std::string obs = Observations("r2_not_utf8");
  CameraObservations cam0 = ReadObservationsCsv(obs + "/cam0.csv");
  cam0.frames[0].frame_id = "\xff\xfe" + cam0.frames[0].frame_id;
  WriteObservationsCsv(obs + "/cam0.csv", cam0);
  const std::string out = obs + "/../out";
  const Outcome r = RunCalibrate({"--observations", obs, "--target",
                                  testing::TestImages(kSet) + "/target.yaml", "--out", out});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(Contains(r.err, "internal error")) << r.err;
  EXPECT_TRUE(Contains(ReadFileToString(out + "/results.json"), "\xef\xbf\xbd"))  // U+FFFD
      << "the frame id was not written with a replacement character";
}

// Defect 7: the output written into the input.
TEST(RoundTwo, OutputIntoTheDatasetIsExit2) {
  const std::string data = CopyDataset(kSet, "r2_out_in_data");
  ExpectBadInput(RunCalibrate({data, "--out", data}), "--out", "is the dataset folder itself");
  ExpectBadInput(RunCalibrate({data, "--out", data + "/cam0"}), "--out",
                 "lies in the camera folder");
  ExpectBadInput(RunCalibrate({data, "--out", data + "/cam1/sub"}), "--out",
                 "lies in the camera folder");
  EXPECT_FALSE(fs::exists(data + "/cam1/sub"));
  EXPECT_FALSE(fs::exists(data + "/results.json"));
  // Beside the camera folders is fine.
  EXPECT_EQ(RunCalibrate({data, "--out", data + "/calibration"}).status, 0);
}

// Defect 8: symlink loops were left out without a word.
TEST(RoundTwo, SymlinkLoopsAreNamed) {
  const std::string data = CopyDataset(kSet, "r2_symlink_loops");
  fs::create_symlink("a.png", data + "/cam0/a.png");             // a.png -> a.png
  fs::create_symlink("c.png", data + "/cam1/b.png");             // b.png <-> c.png
  fs::create_symlink("b.png", data + "/cam1/c.png");
  const std::string out = fs::path(data).parent_path().string() + "/out";
  const Outcome r = RunCalibrate({data, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  int named = 0;
  for (const Json& w : j["warnings"]) {
    const std::string text = w.get<std::string>();
    named += Contains(text, "left out") && Contains(text, "symbolic links") &&
             (Contains(text, "a.png") || Contains(text, "b.png") || Contains(text, "c.png"));
  }
  EXPECT_EQ(named, 3) << j["warnings"].dump(1);
  EXPECT_TRUE(Contains(r.err, "warning: left out")) << r.err;
}

// Defect 11: warnings go to stderr, as `rigcal detect` prints them.
TEST(RoundTwo, CalibratePrintsWarningsOnStderr) {
  const std::string data = CopyDataset(kSet, "r2_warnings_stderr");
  testing::WriteTextFile(data + "/cam0/notes.png", "not an image\n");
  const std::string out = fs::path(data).parent_path().string() + "/out";
  const Outcome r = RunCalibrate({data, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(Contains(r.err, "warning: skipped")) << r.err;
  EXPECT_FALSE(Contains(r.out, "notes.png")) << r.out;
}

// Defect 11: a read-only --out names the folder, not a probe file.
TEST(RoundTwo, ReadOnlyOutputNamesTheFolder) {
  const std::string dir = testing::MakeTempDir("r2_read_only");
  const std::string out = dir + "/ro";
  fs::create_directories(out);
  bool mounted = false;
  if (geteuid() == 0) {
    mounted = ::mount("tmpfs", out.c_str(), "tmpfs", MS_RDONLY, "size=16k") == 0;
  } else {
    ::chmod(out.c_str(), 0555);
  }
  if (geteuid() == 0 && !mounted) GTEST_SKIP() << "cannot mount a read-only tmpfs here";
  const Outcome r = RunCalibrate({testing::TestImages(kSet), "--out", out});
  if (mounted) ::umount2(out.c_str(), MNT_DETACH);
  ::chmod(out.c_str(), 0755);
  ExpectBadInput(r, out, "cannot write into the output folder");
  EXPECT_FALSE(Contains(r.ErrorLine(), ".rigcal_write_test")) << r.err;
}

// Defect 11: an unreadable target.yaml says "permission denied". Root reads everything, so
// as root the run is made as the unprivileged user `nobody` (skipped where that cannot be).
TEST(RoundTwo, UnreadableTargetSaysPermissionDenied) {
  // Everything world-readable but the target: a copy of the set in a /tmp folder.
  const std::string dir = "/tmp/rigcal_r2_unreadable_target";
  fs::remove_all(dir);
  fs::create_directories(dir + "/data");
  fs::copy(testing::TestImages(kSet) + "/cam0", dir + "/data/cam0", fs::copy_options::recursive);
  fs::copy(testing::TestImages(kSet) + "/cam1", dir + "/data/cam1", fs::copy_options::recursive);
  std::system(("chmod -R a+rwX '" + dir + "'").c_str());
  const std::string target = dir + "/target.yaml";
  testing::WriteTextFile(target, ReadFileToString(testing::TestImages(kSet) + "/target.yaml"));
  fs::permissions(target, fs::perms::none);
  const std::string binary = std::string(RIGCAL_BINARY_DIR) + "/rigcal";
  std::string command = "'" + binary + "' calibrate '" + dir + "/data' --target '" + target +
                        "' --out '" + dir + "/out' 2> '" + dir + "/err.txt' > /dev/null";
  if (geteuid() == 0) {
    if (std::system("command -v runuser > /dev/null 2>&1") != 0) GTEST_SKIP() << "no runuser";
    if (std::system(("runuser -u nobody -- test -x '" + binary + "'").c_str()) != 0) {
      GTEST_SKIP() << "the unprivileged user cannot run " << binary;
    }
    command = "runuser -u nobody -- sh -c \"" + command + "\"";
  }
  const int raw = std::system(command.c_str());
  const std::string err = ReadFileToString(dir + "/err.txt");
  EXPECT_EQ(WEXITSTATUS(raw), 2) << err;
  EXPECT_TRUE(Contains(err, "permission denied")) << err;
  EXPECT_TRUE(Contains(err, target)) << err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rigcal
