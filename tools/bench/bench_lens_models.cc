// Benchmark (not a test): rigcal's camera models against their peers on the same corners.
//
// Three lenses side by side before a checkerboard (tools/bench/scenes/lens_models_checkerboard.yaml):
// a strongly distorted rational lens, an OpenCV-fisheye (equidistant) lens and a Mei omni lens
// with radtan distortion. Their corners come from the renderer's geometry (true pixels plus
// N(0, sigma^2) per axis, seeded), full-board views only, so every method sees the same
// corners and no detector is involved. Per lens:
//   rigcal CalibrateIntrinsics with the lens's model and with simpler/other models, and
//   `--models auto`'s selection (SelectCameraModel);
//   cv::calibrateCamera with CALIB_RATIONAL_MODEL and with its default 5 coefficients (rational
//   lens), cv::fisheye::calibrate (equidistant lens), cv::omnidir::calibrate (omni lens);
//   mrcal-calibrate-cameras with LENSMODEL_OPENCV8 (rational lens), when Debian's mrcal is
//   installed (its time includes Python's start-up, about a second).
// Columns: RMS (px), the focal-length error against the truth (%), the time (s, the fastest of
// --repeats runs). rigcal's and OpenCV's RMS are per corner (the 2D residual's length);
// mrcal's, read from its report, is per coordinate (1/sqrt(2) of the per-corner figure).
//
// Usage: build/bench_lens_models [--repeats 3] [--sigma 0.2] [--skip-mrcal]
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <glog/logging.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>

#include "rigcal/io/camchain_yaml.h"
#include "rigcal/pose/intrinsics_calibration.h"
#include "rigcal/pose/model_selection.h"
#include "rigcal/render/observe.h"
#include "rigcal/render/scene.h"
#include "rigcal/render/trajectory.h"

namespace {

using namespace rigcal;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The fastest of `repeats` runs of `job` (seconds); `job` returns false when it failed.
double Fastest(int repeats, const std::function<bool()>& job, bool* ok) {
  double best = 1e300;
  *ok = true;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    *ok = job() && *ok;
    best = std::min(best, Seconds(t0));
  }
  return best;
}

void PrintRow(const std::string& lens, const std::string& method, double rms, double focal_err,
              double seconds, const std::string& note = "") {
  std::printf("| %s | %s | %s | %s | %.3f | %s |\n", lens.c_str(), method.c_str(),
              rms >= 0 ? (std::to_string(rms).substr(0, 6)).c_str() : "-",
              focal_err >= 0 ? (std::to_string(focal_err).substr(0, 6)).c_str() : "-", seconds,
              note.c_str());
  std::fflush(stdout);
}

double FocalErrorPercent(double fx, double fy, const Camera& truth) {
  return 100.0 * std::max(std::abs(fx / truth.fx() - 1.0), std::abs(fy / truth.fy() - 1.0));
}

struct Views {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
};

Views ToOpenCvViews(const CameraObservations& obs) {
  Views v;
  for (const FrameObservations& f : obs.frames) {
    for (const BoardObservation& b : f.result.boards) {
      v.object.emplace_back();
      v.image.emplace_back();
      for (const CornerObservation& c : b.corners) {
        v.object.back().emplace_back(c.point_in_board.x(), c.point_in_board.y(), 0.0f);
        v.image.back().emplace_back(c.pixel.x(), c.pixel.y());
      }
    }
  }
  return v;
}

void RigcalRows(const std::string& lens, const CameraObservations& obs, const Camera& truth,
                const std::vector<CameraModelId>& models, int repeats) {
  for (CameraModelId model : models) {
    IntrinsicsCalibrationResult r;
    bool ok = false;
    const double s = Fastest(repeats, [&] {
      r = CalibrateIntrinsics(model, obs, IntrinsicsCalibrationOptions());
      return r.success;
    }, &ok);
    const bool same = model == truth.model_id;
    PrintRow(lens, "rigcal " + CameraModelName(model), ok ? r.rms_px : -1.0,
             ok && same ? FocalErrorPercent(r.camera.fx(), r.camera.fy(), truth) : -1.0, s,
             ok ? (same ? "the lens's model" : "") : "failed: " + r.message);
  }
  ModelSelectionResult selection;
  bool ok = false;
  const double s = Fastest(1, [&] {
    ModelSelectionOptions options;
    options.num_threads = 1;
    selection = SelectCameraModel(obs, IntrinsicsCalibrationOptions(), options);
    return selection.cross_validated;
  }, &ok);
  PrintRow(lens, "rigcal --models auto", -1.0, -1.0, s,
           "chose " + CameraModelName(selection.chosen));
}

int RunBinary(const std::vector<std::string>& args, const std::string& log) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(out, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// mrcal with LENSMODEL_OPENCV8 on the rational lens's corners (a corners.vnl cache).
void MrcalRow(const std::string& lens, const CameraObservations& obs, const Camera& truth,
              const Board& board) {
  const std::string tool = "/usr/bin/mrcal-calibrate-cameras";
  if (access(tool.c_str(), X_OK) != 0) {
    PrintRow(lens, "mrcal LENSMODEL_OPENCV8", -1, -1, 0.0,
             "not installed (apt-get install mrcal python3-mrcal)");
    return;
  }
  const std::string dir = RIGCAL_BINARY_DIR "/bench_lens_models_work/mrcal";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/corners.vnl");
    f << "# filename x y level\n";
    for (size_t k = 0; k < obs.frames.size(); ++k) {
      for (const BoardObservation& b : obs.frames[k].result.boards) {
        char name[64];
        std::snprintf(name, sizeof name, "cam0-%06zu.png", k);
        for (const CornerObservation& c : b.corners) {
          f << name << " " << c.pixel.x() << " " << c.pixel.y() << " 0\n";
        }
      }
    }
  }
  char focal[32], spacing[32];
  std::snprintf(focal, sizeof focal, "%.0f", truth.fx());
  std::snprintf(spacing, sizeof spacing, "%.4f",
                (board.CornerPoint(1) - board.CornerPoint(0)).norm());
  const auto t0 = std::chrono::steady_clock::now();
  const int status = RunBinary(
      {tool, "--corners-cache", dir + "/corners.vnl", "--lensmodel", "LENSMODEL_OPENCV8",
       "--focal", focal, "--object-spacing", spacing, "--object-width-n",
       std::to_string(board.Cols()), "--object-height-n", std::to_string(board.Rows()),
       "--imagersize", std::to_string(truth.width), std::to_string(truth.height), "--outdir", dir,
       "cam0-*.png"},
      dir + "/log.txt");
  const double seconds = Seconds(t0);
  // RMS from mrcal's report ("RMS reprojection error: X pixels"), the focal length from
  // its model file ('intrinsics': [fx, fy, cx, cy, ...]).
  std::ifstream log(dir + "/log.txt");
  std::stringstream log_text;
  log_text << log.rdbuf();
  double rms = -1.0;
  const std::string text = log_text.str();
  const size_t at = text.find("RMS reprojection error: ");
  if (at != std::string::npos) rms = std::strtod(text.c_str() + at + 24, nullptr);
  double fx = -1, fy = -1;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".cameramodel") continue;
    std::ifstream m(e.path());
    std::stringstream s;
    s << m.rdbuf();
    const std::string model = s.str();
    const size_t i = model.find("'intrinsics'");
    if (i == std::string::npos) continue;
    const char* c = model.c_str() + model.find('[', i) + 1;
    char* end = nullptr;
    fx = std::strtod(c, &end);
    while (*end == ',' || *end == ' ' || *end == '\n') ++end;
    fy = std::strtod(end, nullptr);
  }
  PrintRow(lens, "mrcal LENSMODEL_OPENCV8", rms, fx > 0 ? FocalErrorPercent(fx, fy, truth) : -1.0,
           seconds, status == 0 ? "" : "exit " + std::to_string(status) + " (" + dir + "/log.txt)");
}

}  // namespace

int main(int argc, char** argv) {
  // Ceres logs every solve that stops on a point its model cannot project (the focal-length
  // search of the wide-angle models meets many); rigcal's own binary silences it too.
  FLAGS_minloglevel = google::GLOG_FATAL;
  google::InitGoogleLogging(argv[0]);
  int repeats = 3;
  double sigma = 0.2;
  bool skip_mrcal = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (a == "--sigma" && i + 1 < argc) sigma = std::atof(argv[++i]);
    else if (a == "--skip-mrcal") skip_mrcal = true;
    else {
      std::fprintf(stderr, "usage: bench_lens_models [--repeats 3] [--sigma 0.2] [--skip-mrcal]\n");
      return 2;
    }
  }
  const Scene scene =
      ReadSceneYaml(RIGCAL_SOURCE_DIR "/tools/bench/scenes/lens_models_checkerboard.yaml");
  const Board& board = scene.targets.board(0);
  const int corners = board.Rows() * board.Cols();
  const std::vector<CameraObservations> obs =
      ObserveScene(scene, MakeTrajectory(scene), sigma, 1903, corners);  // full boards only
  std::printf("bench_lens_models: %zu lenses, noise %.2f px, full-board views, fastest of %d\n\n",
              obs.size(), sigma, repeats);
  std::printf("| lens | method | RMS px | focal error %% | time s | note |\n");
  std::printf("|---|---|---:|---:|---:|---|\n");
  const char* lens_names[3] = {"rational", "equidistant", "omni-radtan"};
  for (int k = 0; k < 3; ++k) {
    const std::string lens = std::string(lens_names[k]) + " (" +
                             std::to_string(obs[k].frames.size()) + " views)";
    const Camera& truth = scene.cameras[k];
    const Views views = ToOpenCvViews(obs[k]);
    const cv::Size size(truth.width, truth.height);
    if (k == 0) {
      RigcalRows(lens, obs[k], truth,
                 {CameraModelId::kPinholeRational, CameraModelId::kPinholeRadtan5,
                  CameraModelId::kPinholeRadtan}, repeats);
      for (const int flags : {static_cast<int>(cv::CALIB_RATIONAL_MODEL), 0}) {
        cv::Mat K, D;
        std::vector<cv::Mat> rvecs, tvecs;
        double rms = -1;
        bool ok = false;
        const double s = Fastest(repeats, [&] {
          rms = cv::calibrateCamera(views.object, views.image, size, K, D, rvecs, tvecs, flags);
          return true;
        }, &ok);
        PrintRow(lens, flags ? "cv::calibrateCamera RATIONAL" : "cv::calibrateCamera (5 coeffs)",
                 rms, FocalErrorPercent(K.at<double>(0, 0), K.at<double>(1, 1), truth), s);
      }
      if (!skip_mrcal) MrcalRow(lens, obs[k], truth, board);
    } else if (k == 1) {
      RigcalRows(lens, obs[k], truth,
                 {CameraModelId::kPinholeEquidistant, CameraModelId::kDoubleSphere,
                  CameraModelId::kExtendedUnified, CameraModelId::kPinholeRadtan}, repeats);
      cv::Matx33d K;
      cv::Vec4d D;
      std::vector<cv::Vec3d> rvecs, tvecs;
      double rms = -1;
      bool ok = false;
      const double s = Fastest(repeats, [&] {
        try {
          rms = cv::fisheye::calibrate(
              views.object, views.image, size, K, D, rvecs, tvecs,
              cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW,
              cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
          return true;
        } catch (const cv::Exception&) {
          return false;
        }
      }, &ok);
      PrintRow(lens, "cv::fisheye::calibrate", ok ? rms : -1,
               ok ? FocalErrorPercent(K(0, 0), K(1, 1), truth) : -1, s, ok ? "" : "threw");
    } else {
      RigcalRows(lens, obs[k], truth,
                 {CameraModelId::kOmniRadtan, CameraModelId::kDoubleSphere,
                  CameraModelId::kPinholeRadtan}, repeats);
      std::vector<cv::Mat> object, image;
      for (size_t v = 0; v < views.object.size(); ++v) {
        cv::Mat o(1, static_cast<int>(views.object[v].size()), CV_64FC3);
        cv::Mat p(1, static_cast<int>(views.image[v].size()), CV_64FC2);
        for (size_t i = 0; i < views.object[v].size(); ++i) {
          o.at<cv::Vec3d>(0, static_cast<int>(i)) =
              cv::Vec3d(views.object[v][i].x, views.object[v][i].y, 0.0);
          p.at<cv::Vec2d>(0, static_cast<int>(i)) =
              cv::Vec2d(views.image[v][i].x, views.image[v][i].y);
        }
        object.push_back(o);
        image.push_back(p);
      }
      cv::Mat K, D, xi, idx;
      std::vector<cv::Mat> rvecs, tvecs;
      double rms = -1;
      bool ok = false;
      const double s = Fastest(repeats, [&] {
        try {
          K.release();
          D.release();
          xi.release();
          rms = cv::omnidir::calibrate(
              object, image, size, K, xi, D, rvecs, tvecs, cv::omnidir::CALIB_FIX_SKEW,
              cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10), idx);
          return true;
        } catch (const cv::Exception&) {
          return false;
        }
      }, &ok);
      const bool have = ok && K.rows == 3;
      PrintRow(lens, "cv::omnidir::calibrate", have ? rms : -1,
               have ? FocalErrorPercent(K.at<double>(0, 0), K.at<double>(1, 1), truth) : -1, s,
               have ? "xi " + std::to_string(xi.at<double>(0)).substr(0, 6) + ", " +
                          std::to_string(idx.total()) + " views used"
                    : "threw");
    }
  }
  return 0;
}
