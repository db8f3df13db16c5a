// Benchmark (not a test): how `rigcal calibrate`'s cost grows with the length of a recording.
//
// One long smooth stereo AprilGrid sequence (tools/bench/scenes/scale_stereo.yaml: the EuRoC-like
// rig of test_images/stereo_aprilgrid moving before one Kalibr AprilGrid, 1,500 frames at 20 Hz)
// is made by the renderer's geometry: every corner that VisibleCorners says a camera sees, at its
// true pixel plus N(0, sigma^2) noise per axis (seeded), as the detectors would report it. The
// pipeline (`Calibrate`, as `rigcal calibrate --observations` runs it) then calibrates the first
// 50, 100, 200, 400, 800 and 1,500 frames,
//   given:      with the true intrinsics given (--intrinsics), and
//   calibrated: with the intrinsics calibrated,
// and, on the same corners, cv::stereoCalibrate (OpenCV 4.6) with CALIB_FIX_INTRINSIC and the
// true intrinsics, and free (calibrateCamera per camera, then stereoCalibrate). Every run is a
// forked child, so its peak RSS (getrusage ru_maxrss) is its own; times are the minimum over
// --repeats runs. The growth exponent of each column is the least-squares slope of
// log(time) over log(frames) (all sizes from 100 frames on).
//
// Usage: build/bench_scale [--frames 50,100,200,400,800,1500] [--repeats 1] [--sigma 0.2]
//                          [--threads 0 (all cores)] [--skip-calibrated] [--skip-opencv]
//                          [--opencv-max-frames 200] [--skip-images] [--image-frames 60]
//                          [--skip-mrcal] [--mrcal-max-frames 1500]
//
// From images (last table): the first 60 frames of the same scene rendered into
// build/bench_scale_work, then `build/rigcal calibrate` on them, everything included
// (detection, intrinsics, every model, the report), against a scripted OpenCV pipeline on the
// same images (aruco detection of the tag36h11 markers, calibrateCamera per camera,
// stereoCalibrate), and `rigcal calibrate` with a checkerboard target.yaml on those images
// (how fast the wrong target fails).
//
// mrcal (last table, when /usr/bin/mrcal-calibrate-cameras exists): mrcal takes regular grids
// only, so the same rig and motion with a checkerboard (scenes/scale_stereo_checkerboard.yaml),
// full-board views only; both calibrate the intrinsics; mrcal reads the corners from a
// corners.vnl cache, runs as its command-line tool (its time includes Python's start-up,
// about a second).
#include <sys/resource.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <filesystem>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "opencv_stereo.h"
#include "rigcal/calibration/calibrate.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/render/observe.h"
#include "rigcal/render/render_dataset.h"
#include "rigcal/io/dataset.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/render/scene.h"

namespace rigcal {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<CameraObservations> FirstFrames(const std::vector<CameraObservations>& all, int n) {
  std::vector<CameraObservations> out = all;
  for (CameraObservations& c : out) {
    if (static_cast<int>(c.frames.size()) > n) c.frames.resize(n);
  }
  return out;
}

// One measurement, passed from the forked child to the parent as text.
struct Row {
  bool ok = false;
  double total_s = NAN, intrinsics_s = NAN, extrinsics_s = NAN;
  double rss_mb = NAN;
  double trans_err_mm = NAN, rot_err_deg = NAN, sigma_t_mm = NAN;
  double c_err_mm = NAN, c_sigma_mm = NAN;  // rigcal's Model C (on at most 100 frames)
  int c_frames = 0;
  std::string model;  // recommended model, or the OpenCV variant
  std::string Serialize() const {
    std::ostringstream s;
    s.precision(17);
    s << ok << ' ' << total_s << ' ' << intrinsics_s << ' ' << extrinsics_s << ' ' << rss_mb << ' '
      << trans_err_mm << ' ' << rot_err_deg << ' ' << sigma_t_mm << ' '
      << (model.empty() ? "-" : model) << ' ' << c_err_mm << ' ' << c_sigma_mm << ' '
      << c_frames;
    return s.str();
  }
  static Row Parse(const std::string& text) {
    Row r;
    std::istringstream s(text);
    std::string f[12];
    for (std::string& x : f) s >> x;
    auto num = [](const std::string& x) { return std::strtod(x.c_str(), nullptr); };  // "nan" too
    r.ok = f[0] == "1";
    r.total_s = num(f[1]), r.intrinsics_s = num(f[2]), r.extrinsics_s = num(f[3]);
    r.rss_mb = num(f[4]), r.trans_err_mm = num(f[5]), r.rot_err_deg = num(f[6]);
    r.sigma_t_mm = num(f[7]);
    r.model = f[8] == "-" ? "" : f[8];
    r.c_err_mm = num(f[9]), r.c_sigma_mm = num(f[10]);
    r.c_frames = static_cast<int>(num(f[11]));
    return r;
  }
};

void ErrorAgainst(const Rigid3& T_cam0_cam1, const Rigid3& truth, Row* row) {
  const Rigid3 d = T_cam0_cam1 * truth.Inverse();
  row->trans_err_mm = 1e3 * (T_cam0_cam1.translation - truth.translation).norm();
  row->rot_err_deg = kRadToDeg * Eigen::AngleAxisd(d.rotation).angle();
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // kilobytes on Linux
}

// Runs `job` in a forked child and returns the Row it reports (ok = false if it died).
template <typename Job>
Row InChild(Job job) {
  if (std::getenv("BENCH_SCALE_NO_FORK") != nullptr) return job();  // for heaptrack / perf
  int fds[2];
  if (pipe(fds) != 0) return Row{};
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Row r;
    try {
      r = job();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_scale: %s\n", e.what());
      r.ok = false;
    }
    r.rss_mb = PeakRssMb();
    const std::string text = r.Serialize();
    if (write(fds[1], text.data(), text.size()) < 0) _exit(1);
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buffer[512];
  ssize_t got;
  while ((got = read(fds[0], buffer, sizeof buffer)) > 0) text.append(buffer, got);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (text.empty()) return Row{};
  return Row::Parse(text);
}

Row RunRigcal(const std::vector<CameraObservations>& obs, const Scene& scene, bool given,
              int threads) {
  CalibrationInput input;
  input.dataset = "bench_scale";
  input.targets = scene.targets;
  input.cameras = obs;
  CalibrateOptions options;
  if (given) options.intrinsics = scene.camchain;
  options.num_threads = threads;
  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationReport report = Calibrate(input, options);
  Row r;
  r.total_s = Seconds(t0);
  r.intrinsics_s = report.times.intrinsics_s;
  r.extrinsics_s = report.times.extrinsics_s;
  const ModelReport* c = report.pairs.empty() ? nullptr : report.pairs[0].Model(ExtrinsicModel::kC);
  if (c != nullptr && c->status == ModelStatus::kOk) {
    Row e;
    ErrorAgainst(c->estimate.T_a_b, scene.T_cam_rig[1].Inverse(), &e);
    r.c_err_mm = e.trans_err_mm;
    r.c_sigma_mm = 1e3 * std::sqrt(c->estimate.cov.bottomRightCorner<3, 3>().trace());
    r.c_frames = c->frames_used;
  }
  const ModelReport* m = report.pairs.empty() ? nullptr : report.pairs[0].Recommended();
  if (m == nullptr) return r;
  r.ok = true;
  r.model = ExtrinsicModelName(m->model);
  ErrorAgainst(m->estimate.T_a_b, scene.T_cam_rig[1].Inverse(), &r);
  r.sigma_t_mm = 1e3 * std::sqrt(m->estimate.cov.bottomRightCorner<3, 3>().trace());
  return r;
}

Row RunOpenCv(const std::vector<CameraObservations>& obs, const Scene& scene, bool fixed) {
  const auto t0 = std::chrono::steady_clock::now();
  const testing::OpenCvStereoResult cv = testing::RunOpenCvStereo(
      obs[0], obs[1], 8, fixed, fixed ? &scene.cameras[0] : nullptr,
      fixed ? &scene.cameras[1] : nullptr);
  Row r;
  r.total_s = Seconds(t0);
  r.extrinsics_s = cv.stereo_seconds;
  r.intrinsics_s = cv.seconds - cv.stereo_seconds;
  r.ok = cv.ok;
  r.model = fixed ? "fixed" : "free";
  if (cv.ok) ErrorAgainst(cv.T_cam1_cam0.Inverse(), scene.T_cam_rig[1].Inverse(), &r);
  return r;
}

// Least-squares slope of log(y) over log(x), points with x >= 100 and y > 0.
double GrowthExponent(const std::vector<int>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i] < 100 || !(y[i] > 0)) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    ++n;
  }
  if (n < 2) return NAN;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct Column {
  std::string name;
  std::vector<Row> rows;  // one per frame count
};

Row MinOf(const std::vector<Row>& repeats) {
  Row best = repeats.front();
  for (const Row& r : repeats) {
    if (r.ok && (!best.ok || r.total_s < best.total_s)) best = r;
  }
  for (const Row& r : repeats) best.rss_mb = std::fmax(best.rss_mb, r.rss_mb);
  return best;
}


// --- From images: `rigcal calibrate` on a rendered 60-frame set against a scripted OpenCV
// pipeline (aruco detection, calibrateCamera per camera, stereoCalibrate), and the wrong-target
// probe. rigcal runs as the binary, in a child process.

int RunBinary(const std::vector<std::string>& args, double* seconds, double* rss_mb = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, STDOUT_FILENO);
    dup2(devnull, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  *seconds = Seconds(t0);
  if (rss_mb != nullptr) *rss_mb = usage.ru_maxrss / 1024.0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// OpenCV's own pipeline on the images, as a user's script would run it.
Row OpenCvFromImages(const Dataset& dataset, const TargetSet& targets, const Scene& scene) {
  const auto t0 = std::chrono::steady_clock::now();
  const Board& board = targets.board(0);
  auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  auto params = cv::aruco::DetectorParameters::create();
  params->markerBorderBits = 2;
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<CameraObservations> obs(2);
  for (int c = 0; c < 2; ++c) {
    obs[c].camera_name = "cam" + std::to_string(c);
    obs[c].width = scene.cameras[c].width;
    obs[c].height = scene.cameras[c].height;
  }
  for (const DatasetFrame& f : dataset.frames) {
    for (int c = 0; c < 2; ++c) {
      FrameObservations frame;
      frame.frame_id = f.id;
      const cv::Mat gray = cv::imread(f.image_paths[c], cv::IMREAD_GRAYSCALE);
      std::vector<std::vector<cv::Point2f>> quads;
      std::vector<int> ids;
      cv::aruco::detectMarkers(gray, dict, quads, ids, params);
      BoardObservation b;
      for (size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] >= 36) continue;
        // aruco's corner j of a DICT_APRILTAG_36h11 marker is AprilGrid corner (5 - j) % 4.
        for (int j = 0; j < 4; ++j) {
          CornerObservation corner;
          corner.corner_id = 4 * ids[i] + (5 - j) % 4;
          corner.pixel = Eigen::Vector2d(quads[i][j].x, quads[i][j].y);
          corner.point_in_board = board.CornerPoint(corner.corner_id);
          b.corners.push_back(corner);
        }
      }
      std::sort(b.corners.begin(), b.corners.end(),
                [](const CornerObservation& x, const CornerObservation& y) {
                  return x.corner_id < y.corner_id;
                });
      if (b.NumCorners() >= 8) frame.result.boards.push_back(b);
      obs[c].frames.push_back(frame);
    }
  }
  const testing::OpenCvStereoResult cv = testing::RunOpenCvStereo(obs[0], obs[1], 8, false);
  Row r;
  r.total_s = Seconds(t0);
  r.ok = cv.ok;
  r.model = "opencv";
  if (cv.ok) ErrorAgainst(cv.T_cam1_cam0.Inverse(), scene.T_cam_rig[1].Inverse(), &r);
  return r;
}

void FromImages(const Scene& scene, int frames, int repeats) {
  const std::string root = RIGCAL_BINARY_DIR "/bench_scale_work";
  const std::string data = root + "/stereo_" + std::to_string(frames);
  std::filesystem::remove_all(root);
  RenderOptions render;
  render.max_frames = frames;
  render.overwrite = true;
  const RenderSummary rendered = RenderDataset(scene, render, data);
  const Dataset dataset = DiscoverDataset(data);
  const TargetSet targets = scene.targets;
  const std::string rigcal = RIGCAL_BINARY_DIR "/rigcal";
  double best_rigcal = INFINITY, best_opencv = INFINITY, wrong = INFINITY;
  int status = -1, wrong_status = -1;
  Row opencv;
  for (int r = 0; r < repeats; ++r) {
    double s = 0;
    status = RunBinary({rigcal, "calibrate", data, "--out", root + "/out"}, &s);
    best_rigcal = std::fmin(best_rigcal, s);
    const Row row = InChild([&] { return OpenCvFromImages(dataset, targets, scene); });
    if (row.total_s < best_opencv) best_opencv = row.total_s, opencv = row;
  }
  Row ours;
  try {
    const Camchain chain = ReadCamchainYaml(root + "/out/camchain.yaml");
    ours.ok = status == 0 && chain.cameras.size() == 2 && chain.cameras[1].T_cn_cnm1;
    if (ours.ok) ErrorAgainst(chain.cameras[1].T_cn_cnm1->Inverse(), scene.T_cam_rig[1].Inverse(), &ours);
  } catch (const std::exception&) {
  }
  // The wrong target: a checkerboard description of the AprilGrid images.
  const std::string wrong_data = root + "/wrong_target";
  std::filesystem::create_directories(wrong_data);
  for (const char* cam : {"cam0", "cam1"}) {
    std::filesystem::copy(data + "/" + cam, wrong_data + "/" + cam,
                          std::filesystem::copy_options::recursive);
  }
  {
    std::FILE* f = std::fopen((wrong_data + "/target.yaml").c_str(), "w");
    std::fputs("target_type: 'checkerboard'\ntargetCols: 9\ntargetRows: 6\n"
               "rowSpacingMeters: 0.04\ncolSpacingMeters: 0.04\n", f);
    std::fclose(f);
  }
  for (int r = 0; r < repeats; ++r) {
    double s = 0;
    wrong_status = RunBinary({rigcal, "calibrate", wrong_data, "--out", root + "/wrong_out"}, &s);
    wrong = std::fmin(wrong, s);
  }
  std::printf("\nfrom images: %d rendered stereo frames (%d x %d, rendered in %.1f s), everything "
              "included, minimum of %d run(s)\n", frames, scene.cameras[0].width,
              scene.cameras[0].height, rendered.seconds, repeats);
  std::printf("| pipeline | wall s | ratio | exit | |dt| mm | drot deg |\n|---|---:|---:|---:|---:|---:|\n");
  std::printf("| rigcal calibrate (detect, intrinsics, Models A/B/C, report) | %.2f | 1.00 | %d | %.3f | %.4f |\n",
              best_rigcal, status, ours.trans_err_mm, ours.rot_err_deg);
  std::printf("| OpenCV: aruco + calibrateCamera x2 + stereoCalibrate | %.2f | %.2f | - | %.3f | %.4f |\n",
              best_opencv, best_opencv / best_rigcal, opencv.trans_err_mm, opencv.rot_err_deg);
  std::printf("| rigcal calibrate, checkerboard target.yaml on these images | %.2f | - | %d | - | - |\n",
              wrong, wrong_status);
}

// --- mrcal (Debian's mrcal, when installed) on the same corners: it takes regular grids only,
// so this part uses the checkerboard version of the scene and full-board views only, and
// compares with rigcal with its intrinsics calibrated (mrcal-calibrate-cameras always
// calibrates them; LENSMODEL_OPENCV4 is rigcal's pinhole-radtan).

// T_cam1_cam0 from mrcal's camera-1 model ('extrinsics': rt_cam_ref, ref = camera 0).
bool ReadMrcalExtrinsics(const std::string& path, Rigid3* T_cam1_cam0) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) return false;
  std::string text;
  char buffer[4096];
  size_t got;
  while ((got = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, got);
  std::fclose(f);
  const size_t at = text.find("'extrinsics'");
  if (at == std::string::npos) return false;
  const size_t open = text.find('[', at);
  double v[6];
  const char* c = text.c_str() + open + 1;
  for (double& x : v) {
    char* end = nullptr;
    x = std::strtod(c, &end);
    if (end == c) return false;
    c = end;
    while (*c == ',' || *c == ' ' || *c == '\n') ++c;
  }
  const Eigen::Vector3d r(v[0], v[1], v[2]);
  T_cam1_cam0->rotation = r.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(r.norm(), r.normalized()))
                                       : Eigen::Quaterniond::Identity();
  T_cam1_cam0->translation = Eigen::Vector3d(v[3], v[4], v[5]);
  return true;
}

void Mrcal(const std::vector<int>& frames, int max_frames, double sigma, int threads) {
  const std::string tool = "/usr/bin/mrcal-calibrate-cameras";
  if (access(tool.c_str(), X_OK) != 0) {
    std::printf("\nmrcal: not installed (apt-get install mrcal python3-mrcal), not compared\n");
    return;
  }
  const Scene scene =
      ReadSceneYaml(RIGCAL_SOURCE_DIR "/tools/bench/scenes/scale_stereo_checkerboard.yaml");
  const Board& board = scene.targets.board(0);
  const int corners = board.Rows() * board.Cols();
  const std::vector<CameraObservations> all =
      ObserveScene(scene, MakeTrajectory(scene), sigma, 1611, corners);  // full boards only
  const std::string root = RIGCAL_BINARY_DIR "/bench_scale_work/mrcal";
  std::printf("\nmrcal on the same corners: the checkerboard scene (9 x 6, 80 mm), full-board views "
              "only, intrinsics calibrated by both (mrcal LENSMODEL_OPENCV4, seeded with focal 458 "
              "px)\n");
  std::printf("| frames | rigcal s | rigcal RSS MB | rigcal |dt| mm | rigcal drot deg | mrcal s | "
              "mrcal RSS MB | mrcal |dt| mm | mrcal drot deg | time ratio |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int n : frames) {
    if (n > max_frames) continue;
    const std::vector<CameraObservations> obs = FirstFrames(all, n);
    const Row ours = InChild([&] { return RunRigcal(obs, scene, false, threads); });
    const std::string dir = root + "/" + std::to_string(n);
    std::filesystem::create_directories(dir);
    {
      std::FILE* f = std::fopen((dir + "/corners.vnl").c_str(), "w");
      std::fprintf(f, "# filename x y level\n");
      for (int c = 0; c < 2; ++c) {
        for (size_t k = 0; k < obs[c].frames.size(); ++k) {
          const FrameObservations& fr = obs[c].frames[k];
          if (fr.result.boards.empty()) continue;
          char name[64];
          std::snprintf(name, sizeof name, "cam%d-%06zu.png", c, k);
          for (const CornerObservation& p : fr.result.boards[0].corners) {
            std::fprintf(f, "%s %.6f %.6f 0\n", name, p.pixel.x(), p.pixel.y());
          }
        }
      }
      std::fclose(f);
    }
    double seconds = 0, rss = 0;
    const int status =
        RunBinary({tool, "--corners-cache", dir + "/corners.vnl", "--lensmodel", "LENSMODEL_OPENCV4",
                   "--focal", "458", "--object-spacing", "0.08", "--object-width-n", "9",
                   "--object-height-n", "6", "--imagersize", "752", "480", "--outdir", dir,
                   "cam0-*.png", "cam1-*.png"},
                  &seconds, &rss);
    Row theirs;
    Rigid3 T_cam1_cam0;
    std::string model;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.size() > 13 && name.compare(name.size() - 13, 13, "1.cameramodel") == 0) {
        model = e.path().string();
      }
    }
    if (status == 0 && !model.empty() && ReadMrcalExtrinsics(model, &T_cam1_cam0)) {
      theirs.ok = true;
      ErrorAgainst(T_cam1_cam0.Inverse(), scene.T_cam_rig[1].Inverse(), &theirs);
    }
    std::printf("| %d | %.2f | %.0f | %.3f | %.4f | %.2f | %.0f | %.3f | %.4f | %.2f |\n", n,
                ours.total_s, ours.rss_mb, ours.trans_err_mm, ours.rot_err_deg, seconds, rss,
                theirs.trans_err_mm, theirs.rot_err_deg, seconds / ours.total_s);
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace rigcal

int main(int argc, char** argv) {
  using namespace rigcal;
  std::vector<int> frames = {50, 100, 200, 400, 800, 1500};
  int repeats = 1, threads = 0;
  double sigma = 0.2;
  bool calibrated = true, opencv = true, images = true;
  int opencv_max_frames = 200, image_frames = 60, mrcal_max_frames = 1500;
  bool mrcal = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_scale: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--frames") {
      frames.clear();
      std::stringstream s(next());
      std::string item;
      while (std::getline(s, item, ',')) frames.push_back(std::atoi(item.c_str()));
    } else if (a == "--repeats") {
      repeats = std::max(1, std::atoi(next().c_str()));
    } else if (a == "--sigma") {
      sigma = std::atof(next().c_str());
    } else if (a == "--threads") {
      threads = std::atoi(next().c_str());
    } else if (a == "--skip-calibrated") {
      calibrated = false;
    } else if (a == "--skip-opencv") {
      opencv = false;
    } else if (a == "--skip-images") {
      images = false;
    } else if (a == "--skip-mrcal") {
      mrcal = false;
    } else if (a == "--mrcal-max-frames") {
      mrcal_max_frames = std::atoi(next().c_str());
    } else if (a == "--opencv-max-frames") {
      opencv_max_frames = std::atoi(next().c_str());
    } else if (a == "--image-frames") {
      image_frames = std::atoi(next().c_str());
    } else {
      std::fprintf(stderr,
                   "usage: bench_scale [--frames 50,100,...] [--repeats N] [--sigma PX] "
                   "[--threads N] [--skip-calibrated] [--skip-opencv] [--opencv-max-frames N] "
                   "[--skip-images] [--image-frames N] [--skip-mrcal] [--mrcal-max-frames N]\n");
      return 2;
    }
  }
  const Scene scene = ReadSceneYaml(RIGCAL_SOURCE_DIR "/tools/bench/scenes/scale_stereo.yaml");
  const auto t0 = std::chrono::steady_clock::now();
  const Trajectory trajectory = MakeTrajectory(scene);
  const std::vector<CameraObservations> all = ObserveScene(scene, trajectory, sigma, 1601);
  std::printf("bench_scale: %d frames x %zu cameras (trajectory + observations %.1f s), "
              "pixel noise %.2f px, %d repeat(s), minimum time reported\n",
              trajectory.NumFrames(), all.size(), Seconds(t0), sigma, repeats);

  std::vector<Column> columns;
  columns.push_back({"rigcal, intrinsics given", {}});
  if (opencv) columns.push_back({"stereoCalibrate FIX_INTRINSIC", {}});
  if (calibrated) columns.push_back({"rigcal, intrinsics calibrated", {}});
  if (opencv) columns.push_back({"calibrateCamera + stereoCalibrate", {}});
  for (int n : frames) {
    const std::vector<CameraObservations> obs = FirstFrames(all, n);
    for (Column& col : columns) {
      std::vector<Row> reps;
      for (int r = 0; r < repeats; ++r) {
        if (col.name == "rigcal, intrinsics given") {
          reps.push_back(InChild([&] { return RunRigcal(obs, scene, true, threads); }));
        } else if (col.name == "rigcal, intrinsics calibrated") {
          reps.push_back(InChild([&] { return RunRigcal(obs, scene, false, threads); }));
        } else if (n > opencv_max_frames) {
          reps.push_back(Row{});  // cubic in the frames: hours at 1,500
        } else {
          const bool fixed = col.name == "stereoCalibrate FIX_INTRINSIC";
          reps.push_back(InChild([&] { return RunOpenCv(obs, scene, fixed); }));
        }
      }
      col.rows.push_back(MinOf(reps));
      const Row& r = col.rows.back();
      std::fprintf(stderr, "  %-34s %5d frames: %8.2f s\n", col.name.c_str(), n, r.total_s);
    }
  }
  for (const Column& col : columns) {
    std::printf("\n%s%s\n", col.name.c_str(),
                col.name.rfind("rigcal", 0) == 0
                    ? ""
                    : (" (not run above " + std::to_string(opencv_max_frames) +
                       " frames: --opencv-max-frames)").c_str());
    std::printf("| frames | total s | intrinsics s | extrinsics s | peak RSS MB | model | "
                "|dt| mm | drot deg | sigma_t mm | C: frames | C: |dt| mm | C: sigma_t mm |\n");
    std::printf("|---:|---:|---:|---:|---:|:---:|---:|---:|---:|---:|---:|---:|\n");
    std::vector<double> total, intr, extr;
    for (size_t i = 0; i < frames.size(); ++i) {
      const Row& r = col.rows[i];
      std::printf("| %d | %.2f | %.2f | %.2f | %.0f | %s | %.3f | %.4f | %.3f | %d | %.3f | %.3f |\n",
                  frames[i], r.total_s, r.intrinsics_s, r.extrinsics_s, r.rss_mb,
                  r.ok ? r.model.c_str() : "FAILED", r.trans_err_mm, r.rot_err_deg, r.sigma_t_mm,
                  r.c_frames, r.c_err_mm, r.c_sigma_mm);
      total.push_back(r.total_s);
      intr.push_back(r.intrinsics_s);
      extr.push_back(r.extrinsics_s);
    }
    std::printf("growth exponent (slope of log time over log frames, >= 100 frames): total %.2f, "
                "intrinsics %.2f, extrinsics %.2f\n",
                GrowthExponent(frames, total), GrowthExponent(frames, intr),
                GrowthExponent(frames, extr));
  }
  if (images) FromImages(scene, image_frames, repeats);
  if (mrcal) Mrcal(frames, mrcal_max_frames, sigma, threads);
  return 0;
}
