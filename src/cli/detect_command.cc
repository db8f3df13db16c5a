#include "rigcal/cli/detect_command.h"

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rigcal/cli/command.h"
#include "rigcal/detection/board_detector.h"
#include "rigcal/detection/dataset_detection.h"
#include "rigcal/detection/detection_drawing.h"
#include "rigcal/io/observation_io.h"
#include "rigcal/io/dataset.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"

namespace rigcal::cli {
namespace {

namespace fs = std::filesystem;

// Written whole or not at all, like every other output.
void WriteDrawing(const cv::Mat& gray, const DetectionResult& result, const std::string& path) {
  std::vector<uchar> png;
  cv::imencode(".png", DrawDetections(gray, result), png);
  WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

}  // namespace

int RunDetect(int argc, char** argv) {
  CLI::App app("Detect AprilGrid / AprilTag-grid / checkerboard / ChArUco / circle-grid corners in every image of a dataset\n"
               "and write them as observation CSV files (one per camera).",
               "rigcal detect");
  std::string dataset_dir, target_path, out_dir;
  bool draw = false, verbose = false;
  int threads = 0;
  int tag_border = 0;
  long long max_pixels = kDefaultMaxImagePixels;
  app.add_option("DATASET", dataset_dir, "dataset folder (cam0/, cam1/, ... or left*/right* images)")
      ->required();
  app.add_option("--target", target_path, "target.yaml (default: DATASET/target.yaml)");
  app.add_option("--out", out_dir, "folder for cam0.csv, cam1.csv, ... (created if missing)")->required();
  app.add_flag("--draw", draw, "also write annotated images to OUT/draw/<camera>/");
  app.add_option("--threads", threads, "worker threads (0: all cores)");
  AddTagBorderOption(app, &tag_border);
  app.add_flag("--verbose", verbose, "print every per-image warning");
  app.add_option("--max-image-pixels", max_pixels,
                 "images with more pixels (width x height, read from the file header) are "
                 "skipped without decoding (default 50000000)");
  ParseArgs(app, argc, argv);
  if (threads < 0) throw InputError("", "--threads", "is " + std::to_string(threads) + "; must be >= 0");
  CheckTagBorder(tag_border);

  const Dataset dataset = DiscoverDataset(dataset_dir);
  if (target_path.empty()) target_path = dataset.target_yaml_path;
  if (target_path.empty()) {
    throw InputError(dataset_dir, "target.yaml", "the dataset has no target.yaml; pass --target FILE");
  }
  const TargetSet targets = ReadTargetYaml(target_path);
  DetectorOptions options;
  options.aprilgrid.border_bits = tag_border;
  options.max_image_pixels = max_pixels;
  if (max_pixels <= 0) {
    throw InputError("", "--max-image-pixels", "is " + std::to_string(max_pixels) + "; must be > 0");
  }
  options.Check();
  {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec || !fs::is_directory(out_dir)) {
      throw InputError(out_dir, "--out", "cannot create the output folder: " + ec.message());
    }
    if (draw) {
      for (const auto& cam : dataset.cameras) fs::create_directories(fs::path(out_dir) / "draw" / cam.name, ec);
    }
  }

  DatasetDetectionOptions detect_options;
  detect_options.detector = options;
  detect_options.num_threads = threads;
  if (draw) {
    detect_options.on_image = [&](int camera, const std::string& path, const cv::Mat& gray,
                                  const DetectionResult& result) {
      WriteDrawing(gray, result,
           (fs::path(out_dir) / "draw" / dataset.cameras[camera].name /
            (fs::path(path).stem().string() + ".png"))
               .string());
    };
  }
  // A few images first: a target that is not the printed board fails in seconds.
  ThrowIfWrongTarget(ProbeTarget(dataset, targets, options, 8, threads), targets, target_path);
  const DatasetDetection detection = DetectDataset(dataset, targets, detect_options);
  const std::vector<CameraObservations>& cameras = detection.cameras;
  for (int c = 0; c < dataset.NumCameras(); ++c) {
    WriteObservationsCsv((fs::path(out_dir) / ("cam" + std::to_string(c) + ".csv")).string(),
                         cameras[c]);
  }
  if (verbose) {
    for (const auto& cam : cameras) {
      for (const auto& f : cam.frames) {
        for (const auto& w : f.result.warnings) {
          std::cerr << "rigcal detect: " << cam.camera_name << " " << f.frame_id << ": " << w << "\n";
        }
      }
    }
  }
  for (const auto& w : detection.warnings) std::cerr << "rigcal detect: warning: " << w << "\n";
  std::cout << "rigcal detect: " << targets.NumBoards() << " board(s) from " << target_path << ", "
            << detection.num_threads_used << " thread(s)\n";
  for (int c = 0; c < dataset.NumCameras(); ++c) {
    std::cout << "  " << cameras[c].camera_name << " -> cam" << c << ".csv: "
              << detection.num_images[c] << " images, " << detection.num_with_board[c]
              << " with a board, " << detection.num_corners[c] << " corners, "
              << detection.num_unreadable[c] << " unreadable (skipped)\n";
  }
  if (!dataset.skipped.empty()) {
    std::cout << "  " << dataset.skipped.size() << " file(s) left out of the dataset (see warnings)\n";
  }
  std::cout << "  observations written to " << out_dir << "\n";
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace rigcal::cli
