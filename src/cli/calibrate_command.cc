#include "rigcal/cli/calibrate_command.h"

#include <algorithm>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "rigcal/calibration/calibrate.h"
#include "rigcal/cli/command.h"
#include "rigcal/cli/config_file.h"
#include "rigcal/detection/board_detector.h"
#include "rigcal/detection/dataset_detection.h"
#include "rigcal/io/observation_io.h"
#include "rigcal/io/dataset.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/data/frame_sync.h"
#include "rigcal/report/console_summary.h"
#include "rigcal/report/html_report.h"
#include "rigcal/report/results_writer.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/cleanup.h"
#include "rigcal/util/error.h"

namespace rigcal::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Removes the folders PrepareOutputFolder created, as long as they are
// empty: a run that fails with exit status 2 leaves no trace in OUTDIR.
void RemoveCreatedFolders(const std::vector<fs::path>& created) {
  std::error_code ec;
  for (const fs::path& p : created) {
    if (!fs::is_empty(p, ec) || ec) return;
    fs::remove(p, ec);
  }
}

// Creates OUTDIR if needed and proves it writable, before any work is done,
// so that a bad --out fails fast with nothing written. Returns the folders
// it created, deepest first (for RemoveCreatedFolders).
std::vector<fs::path> PrepareOutputFolder(const std::string& out_dir) {
  std::vector<fs::path> created;
  std::error_code ec;
  for (fs::path p = fs::absolute(out_dir, ec); !ec && !p.empty() && !fs::exists(p, ec);
       p = p.parent_path()) {
    created.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) {
    throw InputError(out_dir, "--out",
                     "cannot create the output folder" + (ec ? " (" + ec.message() + ")" : "") +
                         "; choose a writable location");
  }
  const std::string probe = (fs::path(out_dir) / ".rigcal_write_test").string();
  try {
    WriteFileAtomically(probe, "");
  } catch (const InputError& e) {
    RemoveCreatedFolders(created);
    // Name the folder the user gave, not the probe file.
    throw InputError(out_dir, "--out",
                     "cannot write into the output folder (" + e.problem() +
                         "); choose a writable location");
  }
  fs::remove(probe, ec);
  return created;
}

// OUTDIR must not be the dataset folder or lie in a camera folder: the next run would
// find rigcal's outputs among the images.
void ThrowIfOutputInsideDataset(const Dataset& dataset, const std::string& out_dir) {
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(fs::absolute(out_dir), ec);
  if (ec) return;
  const auto inside = [&](const std::string& folder) {
    std::error_code e;
    const fs::path f = fs::weakly_canonical(fs::absolute(folder), e);
    if (e) return false;
    const auto [fi, oi] = std::mismatch(f.begin(), f.end(), out.begin(), out.end());
    return fi == f.end();  // out is f or below it
  };
  std::error_code e;
  if (out == fs::weakly_canonical(fs::absolute(dataset.root), e)) {
    throw InputError(out_dir, "--out",
                     "is the dataset folder itself; write the results beside it, e.g. --out " +
                         (fs::path(dataset.root).parent_path() / "calibration").string());
  }
  for (const DatasetCamera& c : dataset.cameras) {
    if (inside(c.folder)) {
      throw InputError(out_dir, "--out",
                       "lies in the camera folder " + c.folder +
                           ", where the next run would take rigcal's outputs for images; "
                           "choose a folder outside the dataset's camera folders");
    }
  }
}

// The calibration files in OUTDIR (camchain.yaml, stereo_*.yaml), sorted: what an earlier
// run left that this run must replace or remove, so that no script picks up a calibration
// the current data does not support.
std::vector<std::string> CalibrationFileNames(const fs::path& out) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    const bool stereo = name.rfind("stereo_", 0) == 0 && e.path().extension() == ".yaml";
    std::error_code st;
    if ((name == "camchain.yaml" || stereo) && e.is_regular_file(st)) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// Who holds the flock on the folder open as `fd`, from /proc/locks, as " (pid N: command)";
// empty when that cannot be told.
std::string LockHolder(int fd) {
  struct stat st;
  if (::fstat(fd, &st) != 0) return "";
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    std::istringstream in(line);
    std::string index, kind, mode, access, pid, id;
    if (!(in >> index >> kind)) continue;
    if (kind == "->") in >> kind;  // a waiter's line
    if (!(in >> mode >> access >> pid >> id) || kind != "FLOCK") continue;
    const size_t colon = id.rfind(':');
    if (colon == std::string::npos || id.substr(colon + 1) != std::to_string(st.st_ino)) continue;
    std::ifstream cmdline("/proc/" + pid + "/cmdline");
    std::string command((std::istreambuf_iterator<char>(cmdline)), std::istreambuf_iterator<char>());
    std::replace(command.begin(), command.end(), '\0', ' ');
    while (!command.empty() && command.back() == ' ') command.pop_back();
    return " (pid " + pid + (command.empty() ? "" : ": " + command) + ")";
  }
  return "";
}

// An advisory lock on OUTDIR for the whole run: a second run into the same folder stops
// with exit 2 and names the holder, instead of interleaving its files with the first's.
class OutputFolderLock {
 public:
  explicit OutputFolderLock(const std::string& dir) {
    fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) return;
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const std::string holder = LockHolder(fd_);
      ::close(fd_);
      fd_ = -1;
      throw InputError(dir, "--out",
                       "is in use by another rigcal run" + holder +
                           "; wait for it to finish or choose another folder");
    }
  }
  ~OutputFolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
};

CalibrateOptions MakeOptions(const std::string& model, const std::vector<std::string>& models,
                             const std::string& motion_pairs, const std::string& intrinsics_path) {
  CalibrateOptions options;
  if (model != "auto") {
    options.model = ParseExtrinsicModel(model);
    if (!options.model) {
      throw InputError("", "--model", "is '" + model + "'; expected auto, A, B or C");
    }
  }
  if (models.size() == 1 && models[0] == "auto") {
    options.select_camera_models = true;
  } else if (!models.empty()) {
    options.camera_models.clear();
    for (const std::string& m : models) {
      if (m == "auto") {
        throw InputError("", "--models",
                         "'auto' chooses every camera's model; give it alone, or name one "
                         "model per camera");
      }
      options.camera_models.push_back(ParseCameraModelName(m, "", "--models"));
    }
  }
  const std::optional<MotionPairSelection> selection = ParseMotionPairSelection(motion_pairs);
  if (!selection) {
    throw InputError("", "--motion-pairs",
                     "is '" + motion_pairs + "'; expected consecutive or large-rotation");
  }
  options.odometry_options.selection = *selection;
  if (!intrinsics_path.empty()) {
    options.intrinsics = ReadCamchainYaml(intrinsics_path);
    options.intrinsics_file = intrinsics_path;
  }
  return options;
}

// The report's warnings (skipped images, dropped rows, frames missing in some cameras) on
// stderr, as `rigcal detect` prints its own.
void PrintWarnings(const CalibrationReport& report) {
  for (const std::string& w : report.warnings) std::cerr << "rigcal calibrate: warning: " << w << "\n";
}

// The diagnosis line of exit status 3.
std::string RefusalMessage(const CalibrationReport& report) {
  std::string msg = "no calibration written:";
  for (const std::string& r : report.Refusals()) msg += " " + r + (r.back() == ';' ? "" : ";");
  return msg + " see results.json and report.html";
}

// Observation CSVs read with --observations, made usable or refused with one line:
//   - a file without `# image_size:` takes the size from --intrinsics, or is exit 2;
//   - rows whose board coordinates disagree with the target (by more than 1 mm) are
//     dropped with a warning naming the file; when most rows of a camera disagree, the
//     observations were made with another target: exit 2.
void CheckObservations(const std::string& dir, const CalibrateOptions& options,
                       CalibrationInput* input) {
  for (size_t i = 0; i < input->cameras.size(); ++i) {
    CameraObservations& cam = input->cameras[i];
    const std::string file = (fs::path(dir) / ("cam" + std::to_string(i) + ".csv")).string();
    if (cam.width <= 0 || cam.height <= 0) {
      if (options.intrinsics && i < options.intrinsics->cameras.size()) {
        cam.width = options.intrinsics->cameras[i].intrinsics.width;
        cam.height = options.intrinsics->cameras[i].intrinsics.height;
      } else {
        throw InputError(file, "image_size",
                         "is missing; add the line '# image_size: WIDTH HEIGHT' (pixels) "
                         "before the header, or pass --intrinsics with the cameras' resolution");
      }
    }
    long long total = 0, mismatched = 0;
    std::string example;
    for (FrameObservations& f : cam.frames) {
      for (BoardObservation& b : f.result.boards) {
        const Board* board = input->targets.FindBoardById(b.board_id);
        std::vector<CornerObservation> kept;
        for (const CornerObservation& c : b.corners) {
          ++total;
          const Eigen::Vector3d* expected = nullptr;
          if (board != nullptr) {
            const auto it = board->corners().find(c.corner_id);
            if (it != board->corners().end()) expected = &it->second;
          }
          if (expected != nullptr && (*expected - c.point_in_board).norm() <= 1e-3) {
            kept.push_back(c);
            continue;
          }
          ++mismatched;
          if (!example.empty()) continue;
          char buf[256];
          std::snprintf(buf, sizeof(buf), "frame %s, board %d, corner %d at (%.4g, %.4g, %.4g) m",
                        f.frame_id.c_str(), b.board_id, c.corner_id, c.point_in_board.x(),
                        c.point_in_board.y(), c.point_in_board.z());
          example = buf;
          if (board == nullptr) {
            example += ": the target has no board " + std::to_string(b.board_id);
          } else if (expected == nullptr) {
            example += ": the board has no such corner";
          } else {
            std::snprintf(buf, sizeof(buf), ", the target's (%.4g, %.4g, %.4g) m", expected->x(),
                          expected->y(), expected->z());
            example += buf;
          }
        }
        b.corners = std::move(kept);
      }
    }
    if (total > 0 && 2 * mismatched > total) {
      throw InputError(file, "x,y,z",
                       std::to_string(mismatched) + " of " + std::to_string(total) +
                           " rows disagree with the target's board geometry (e.g. " + example +
                           "); pass the target.yaml the observations were made with");
    }
    if (mismatched > 0) {
      input->warnings.push_back(file + ": dropped " + std::to_string(mismatched) + " of " +
                                std::to_string(total) +
                                " rows whose board coordinates disagree with the target by "
                                "more than 1 mm (first: " + example + ")");
    }
  }
}

// A camera whose every image was skipped cannot be calibrated: say so with
// the first image's reason (the skip warnings are not printed on exit 2).
void ThrowIfACameraHasNoReadableImage(const Dataset& dataset, const DatasetDetection& detection) {
  for (int c = 0; c < dataset.NumCameras(); ++c) {
    const int n = detection.num_images[c];
    if (n == 0 || detection.num_unreadable[c] < n) continue;
    const std::string folder = dataset.cameras[c].folder;
    std::string example;
    for (const std::string& w : detection.warnings) {
      if (w.rfind("skipped " + folder, 0) == 0) {
        example = " (" + w.substr(8, w.find("; replace") - 8) + ")";
        break;
      }
    }
    throw InputError(folder, "",
                     "all " + std::to_string(n) + " images were skipped as unreadable" + example +
                         "; give the camera readable 8-bit images of one size");
  }
}

// Everything after the checks of RunCalibrate: detection (or the given
// observations), calibration, and the output files.
// What a calibrate run reads and writes besides CalibrateOptions.
struct RunSetup {
  std::optional<Dataset> dataset;  // empty with --observations
  std::string observations_dir;
  std::string out_dir;
  DatasetDetectionOptions detection;
  RunProvenance provenance;  // options without "threads" (Calibrate resolves it)
};

int DetectCalibrateAndWrite(RunSetup setup, const CalibrateOptions& options,
                            CalibrationInput* input) {
  const std::optional<Dataset>& dataset = setup.dataset;
  const std::string& observations_dir = setup.observations_dir;
  const std::string& out_dir = setup.out_dir;
  const int threads = setup.detection.num_threads;
  const Clock::time_point t_detect = Clock::now();
  if (!observations_dir.empty()) {
    input->cameras = ReadObservationsFolder(observations_dir);
    if (input->target_file.empty()) {
      input->targets = TargetFromObservations(input->cameras, observations_dir);
    }
    CheckObservations(observations_dir, options, input);
  } else {
    const DatasetDetectionOptions& detect_options = setup.detection;
    // A few images first: a target that is not the printed board fails in seconds.
    ThrowIfWrongTarget(ProbeTarget(*dataset, input->targets, detect_options.detector, 8, threads),
                       input->targets, input->target_file);
    DatasetDetection detection = DetectDataset(*dataset, input->targets, detect_options);
    ThrowIfACameraHasNoReadableImage(*dataset, detection);
    input->cameras = std::move(detection.cameras);
    input->warnings = std::move(detection.warnings);
    // Image files the dataset left out (broken links, duplicates, hidden files): named, never
    // dropped silently. Folders without images are not worth a warning.
    for (const SkippedFile& f : dataset->skipped) {
      static const std::set<std::string> kImageExtensions = {".png", ".jpg",  ".jpeg", ".pgm",
                                                             ".ppm", ".bmp",  ".tif",  ".tiff"};
      std::string ext = fs::path(f.path).extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
      if (kImageExtensions.count(ext)) input->warnings.push_back("left out " + f.path + ": " + f.reason);
    }
    // The images, for cameras whose motions come from visual odometry.
    input->images.resize(dataset->cameras.size());
    for (const DatasetFrame& f : dataset->frames) {
      for (size_t c = 0; c < dataset->cameras.size(); ++c) {
        if (!f.HasImage(c)) continue;
        input->images[c].frame_ids.push_back(f.id);
        input->images[c].paths.push_back(f.image_paths[c]);
      }
    }
  }
  const FrameSynchronization sync = SynchronizeFrames(input->cameras);
  const std::vector<std::string> partial = sync.PartialFrameIds();
  if (!partial.empty()) {
    std::string w = std::to_string(partial.size()) + " frame(s) are missing in some cameras:";
    for (size_t i = 0; i < partial.size() && i < 8; ++i) w += " " + partial[i];
    input->warnings.push_back(w + (partial.size() > 8 ? " ..." : ""));
  }
  const double detection_s = std::chrono::duration<double>(Clock::now() - t_detect).count();

  CalibrationReport report = Calibrate(*input, options);
  report.times.detection_s = detection_s;
  report.provenance.command_line = std::move(setup.provenance.command_line);
  report.provenance.options = std::move(setup.provenance.options);
  report.provenance.options.push_back(
      {"threads", {std::to_string(report.options.num_threads)}, false, true});

  const Clock::time_point t_report = Clock::now();
  const fs::path out(out_dir);
  const bool color = isatty(STDOUT_FILENO) != 0;
  // Every output of the run goes in as one set (CommitOutputSet): a reader of OUTDIR sees
  // the earlier run's files or this run's, never a mix, whenever the run stops.
  std::vector<std::pair<std::string, std::string>> files;
  std::set<std::string> names;
  const bool refused = !report.Refusals().empty();
  if (!refused) {
    try {
      files.emplace_back("camchain.yaml", CamchainYamlToString(CamchainFromReport(report)));
    } catch (const InputError& e) {
      throw InputError((out / "camchain.yaml").string(), e.field(),
                       "cannot write an invalid camchain: " + e.problem());
    }
    // A stereo file per pair that can be rectified: two cameras, or, in a larger rig, each
    // pair that sees a common board (its transform is the rig's).
    for (size_t i = 0; i < report.pairs.size(); ++i) {
      const PairReport& p = report.pairs[i];
      const bool rig = report.cameras.size() >= 3;
      if (rig && !(report.rig.edges.at(i).common_board_frames > 0 &&
                   RigTransform(report, p.camera_b, p.camera_a).has_value())) {
        continue;
      }
      const std::string name = "stereo_" + report.cameras[p.camera_a].name + "_" +
                               report.cameras[p.camera_b].name + ".yaml";
      const Camera& cam_a = report.cameras[p.camera_a].camera;
      const Camera& cam_b = report.cameras[p.camera_b].camera;
      if (!CameraModelIsPinhole(cam_a.model_id) || !CameraModelIsPinhole(cam_b.model_id)) {
        const Camera& wide = CameraModelIsPinhole(cam_a.model_id) ? cam_b : cam_a;
        report.warnings.push_back(name + " not written: OpenCV's stereo rectification "
                                  "(cv::stereoRectify, cv::initUndistortRectifyMap) has no " +
                                  CameraModelName(wide.model_id) +
                                  " model; camchain.yaml and results.json carry the pair");
        continue;
      }
      files.emplace_back("stereo_" + report.cameras[p.camera_a].name + "_" +
                             report.cameras[p.camera_b].name + ".yaml",
                         StereoFileString(report, static_cast<int>(i)));
    }
  }
  report.times.report_s = std::chrono::duration<double>(Clock::now() - t_report).count();
  files.emplace_back("report.html", HtmlReportString(report));
  files.emplace_back("results.json", ResultsJsonString(report));
  files.emplace_back("config.yaml",
                     ConfigYaml(report.provenance.options,
                                "The options of this run (rigcal " + report.provenance.version +
                                    "). Repeat it, from the folder it was started "
                                    "in (relative paths are relative to it), with\n"
                                    "  rigcal calibrate --config OUTDIR/config.yaml --out "
                                    "NEW_FOLDER"));
  for (const auto& f : files) names.insert(f.first);
  // An earlier run's calibration files that this run does not write (all of them on exit
  // 3: no stale calibration survives beside the diagnosis).
  std::vector<std::string> stale;
  for (const std::string& name : CalibrationFileNames(out)) {
    if (!names.count(name)) stale.push_back(name);
  }
  CommitOutputSet(out_dir, files, stale);
  std::cout << ConsoleSummary(report, color, /*include_warnings=*/false);
  PrintWarnings(report);
  if (refused) {
    if (!stale.empty()) {
      std::string list;
      for (const std::string& f : stale) list += (list.empty() ? "" : ", ") + f;
      std::cerr << "rigcal calibrate: removed the earlier run's " << list << " from " << out_dir
                << " (they no longer match results.json)\n";
    }
    std::cerr << "rigcal calibrate: " << RefusalMessage(report) << "\n";
    return static_cast<int>(ExitCode::kUnobservable);
  }
  const bool any_stereo = std::any_of(files.begin(), files.end(), [](const auto& f) {
    return f.first.rfind("stereo_", 0) == 0;
  });
  std::printf("\nwrote %s: camchain.yaml, results.json, report.html, config.yaml%s\n", out_dir.c_str(),
              any_stereo ? ", stereo_*.yaml" : "");
  std::printf("time: detection %.2f s, intrinsics %.2f s, extrinsics %.2f s, report %.2f s\n",
              report.times.detection_s, report.times.intrinsics_s, report.times.extrinsics_s,
              std::chrono::duration<double>(Clock::now() - t_report).count());
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace

int RunCalibrate(int argc, char** argv) {
  // From here on SIGINT and SIGTERM remove this run's temporaries and exit 130 / 143.
  InstallCleanupOnSignal();
  CLI::App app(
      "Calibrate a camera rig: detect boards (or read observations), calibrate or load the\n"
      "intrinsics, and estimate every camera pair with the paper's Models A (AX=B), B (AX=YB)\n"
      "and C (AX=XB); compare them, recommend one, write camchain.yaml, results.json,\n"
      "report.html, config.yaml and OpenCV stereo files to OUTDIR.",
      "rigcal calibrate");
  std::string dataset_dir, target_path, intrinsics_path, observations_dir, out_dir;
  std::string model = "auto", motion_pairs = "consecutive", odometry = "auto";
  std::string board_copies = "auto";
  long long max_pixels = kDefaultMaxImagePixels;
  int model_c_max_frames = BoardOdometryOptions().max_frames;
  std::vector<std::string> models;
  int threads = 0, tag_border = 0;
  ConfigKeys config_keys;
  AddConfigOption(app, &config_keys);
  app.add_option("DATASET", dataset_dir, "dataset folder (cam0/, cam1/, ... or left*/right* images)");
  app.add_option("--target", target_path,
                 "target.yaml (default: DATASET/target.yaml; with --observations and no target "
                 "file, the boards are the CSV files' board coordinates)");
  app.add_option("--intrinsics", intrinsics_path,
                 "camchain.yaml with known intrinsics for every camera (not calibrated then)");
  app.add_option("--observations", observations_dir,
                 "folder of observation CSVs (rigcal detect output) used instead of images");
  app.add_option("--models", models,
                 "camera model: pinhole-radtan (default), pinhole-radtan5, pinhole-rational, "
                 "pinhole-equi, omni-radtan, omni-none, ds-none or eucm-none, one for all or one "
                 "per camera; or auto: choose each camera's by cross-validation");
  app.add_option("--model", model, "auto (default), A, B or C: the model to recommend");
  app.add_option("--motion-pairs", motion_pairs,
                 "frame pairs for Model C: consecutive (default) or large-rotation");
  app.add_option("--model-c-max-frames", model_c_max_frames,
                 "Model C on board odometry uses at most this many frames, spread evenly over "
                 "the rig's rotation (default 100; 0: all, slow on long recordings)");
  app.add_option("--odometry", odometry,
                 "Model C motions: auto (default: board odometry, monocular visual odometry for a "
                 "camera that sees no board), board, or visual (visual odometry for every camera "
                 "that sees a board in fewer than 3 frames)");
  app.add_option("--board-copies", board_copies,
                 "a board id that two cameras see in the same frames: auto (default: one board, "
                 "unless the data fit two prints with the same tag ids better), shared (always "
                 "one board), per-camera (each camera faces its own print)");
  AddTagBorderOption(app, &tag_border);
  app.add_option("--max-image-pixels", max_pixels,
                 "images with more pixels (width x height, read from the file header) are "
                 "skipped without decoding (default 50000000)");
  app.add_option("--threads", threads,
                 "threads for detection, cameras, board poses, pairs and models (0: all cores); "
                 "the results do not depend on it");
  app.add_option("--out", out_dir, "output folder (created if missing)")->required();
  ParseArgs(app, argc, argv);
  try {
    if (threads < 0) {
      throw InputError("", "--threads", "is " + std::to_string(threads) + "; must be >= 0");
    }
    CheckTagBorder(tag_border);
    if (dataset_dir.empty() && observations_dir.empty()) {
      throw InputError("", "DATASET", "is missing; give a dataset folder or --observations DIR");
    }

    // Everything that can be checked before the work starts.
    CalibrateOptions options = MakeOptions(model, models, motion_pairs, intrinsics_path);
    const std::optional<OdometrySource> source = ParseOdometrySource(odometry);
    if (!source) {
      throw InputError("", "--odometry", "is '" + odometry + "'; expected auto, board or visual");
    }
    options.odometry = *source;
    if (max_pixels <= 0) {
      throw InputError("", "--max-image-pixels",
                       "is " + std::to_string(max_pixels) + "; must be > 0");
    }
    options.visual_odometry_options.max_image_pixels = max_pixels;
    options.odometry_options.max_frames = model_c_max_frames;
    options.num_threads = threads;
    options.show_progress = true;
    const std::optional<BoardCopies> copies = ParseBoardCopies(board_copies);
    if (!copies) {
      throw InputError("", "--board-copies",
                       "is '" + board_copies + "'; expected auto, shared or per-camera");
    }
    options.board_copies = *copies;
    options.Check();
    CalibrationInput input;
    input.dataset = dataset_dir.empty() ? observations_dir : dataset_dir;
    RunSetup setup;
    setup.observations_dir = observations_dir;
    setup.out_dir = out_dir;
    if (!dataset_dir.empty() && observations_dir.empty()) setup.dataset = DiscoverDataset(dataset_dir);
    if (target_path.empty() && setup.dataset) target_path = setup.dataset->target_yaml_path;
    if (target_path.empty() && !dataset_dir.empty() &&
        fs::exists(fs::path(dataset_dir) / "target.yaml")) {
      target_path = (fs::path(dataset_dir) / "target.yaml").string();
    }
    if (target_path.empty() && observations_dir.empty()) {
      throw InputError(input.dataset, "target.yaml",
                       "no target.yaml in the dataset folder; pass --target FILE");
    }
    // Observations without a target file: the boards are the files' board coordinates
    // (read with them, DetectCalibrateAndWrite).
    if (!target_path.empty()) input.targets = ReadTargetYaml(target_path);
    input.target_file = target_path;
    setup.detection.num_threads = threads;
    setup.detection.detector.max_image_pixels = max_pixels;
    setup.detection.detector.aprilgrid.border_bits = tag_border;
    setup.detection.detector.Check();
    // The run's options, resolved, as --config reads them (results.json, config.yaml).
    setup.provenance.command_line.assign(argv, argv + argc);
    setup.provenance.command_line.front() = "rigcal calibrate";
    auto add = [&setup](const std::string& key, std::vector<std::string> values, bool list = false,
                        bool number = false) {
      setup.provenance.options.push_back({key, std::move(values), list, number});
    };
    if (!dataset_dir.empty()) add("dataset", {dataset_dir});
    if (!observations_dir.empty()) add("observations", {observations_dir});
    if (!target_path.empty()) add("target", {target_path});
    if (!intrinsics_path.empty()) add("intrinsics", {intrinsics_path});
    std::vector<std::string> model_names;
    for (CameraModelId id : options.camera_models) model_names.push_back(CameraModelName(id));
    if (options.select_camera_models) model_names = {"auto"};
    add("models", model_names, true);
    add("model", {model});
    add("motion-pairs", {motion_pairs});
    add("model-c-max-frames", {std::to_string(model_c_max_frames)}, false, true);
    add("odometry", {odometry});
    add("board-copies", {board_copies});
    add("tag-border", {std::to_string(tag_border)}, false, true);
    add("max-image-pixels", {std::to_string(max_pixels)}, false, true);

    if (setup.dataset) ThrowIfOutputInsideDataset(*setup.dataset, out_dir);
    const std::vector<fs::path> created = PrepareOutputFolder(out_dir);
    // Folders this run created go again if it is interrupted (rmdir: only while empty).
    std::vector<std::unique_ptr<ScopedCleanup>> created_cleanup;
    for (auto it = created.rbegin(); it != created.rend(); ++it) {
      created_cleanup.push_back(std::make_unique<ScopedCleanup>(it->string(), true));
    }
    try {
      const OutputFolderLock lock(out_dir);
      return DetectCalibrateAndWrite(std::move(setup), options, &input);
    } catch (...) {
      RemoveCreatedFolders(created);
      throw;
    }
  } catch (const InputError& e) {
    RethrowNamingConfigFile(e, config_keys, argc, argv);
  }
}

}  // namespace rigcal::cli
