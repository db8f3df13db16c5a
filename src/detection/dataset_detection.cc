#include "rigcal/detection/dataset_detection.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "rigcal/detection/checkerboard_detector.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

struct Task {
  int camera = 0;
  int frame = 0;
  std::string path;
  DetectionResult result;
  int width = 0, height = 0;
};

class Progress {
 public:
  Progress(int total, bool enabled, std::string label)
      : total_(total), enabled_(enabled), tty_(isatty(STDERR_FILENO) == 1), label_(std::move(label)) {}
  void Tick() {
    const int done = ++done_;
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (tty_) {
      const int width = 40, filled = total_ ? width * done / total_ : width;
      std::cerr << "\r" << label_ << " [" << std::string(filled, '#')
                << std::string(width - filled, ' ') << "] " << done << "/" << total_ << " images"
                << std::flush;
      if (done == total_) std::cerr << "\n";
    } else {
      const int step = std::max(1, total_ / 10);
      if (done % step == 0 || done == total_) {
        std::cerr << label_ << ": " << done << "/" << total_ << " images\n";
      }
    }
  }

 private:
  int total_;
  bool enabled_;
  bool tty_;
  std::string label_;
  std::atomic<int> done_{0};
  std::mutex mutex_;
};

}  // namespace

void DatasetDetectionOptions::Check() const {
  if (num_threads < 0) {
    throw InputError("", "--threads", "is " + std::to_string(num_threads) + "; must be >= 0");
  }
  detector.Check();
}

DatasetDetection DetectDataset(const Dataset& dataset, const TargetSet& targets,
                               const DatasetDetectionOptions& options) {
  options.Check();
  const int num_cameras = dataset.NumCameras();
  std::vector<Task> tasks;
  for (int f = 0; f < static_cast<int>(dataset.frames.size()); ++f) {
    for (int c = 0; c < num_cameras; ++c) {
      if (!dataset.frames[f].HasImage(c)) continue;
      Task t;
      t.camera = c;
      t.frame = f;
      t.path = dataset.frames[f].image_paths[c];
      tasks.push_back(std::move(t));
    }
  }
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int num_threads = std::max(
      1, std::min<int>(options.num_threads > 0 ? options.num_threads : hw,
                       static_cast<int>(tasks.size())));
  Progress progress(static_cast<int>(tasks.size()), options.show_progress, options.progress_label);
  std::atomic<size_t> next{0};
  std::mutex callback_mutex, error_mutex;
  std::string worker_error;
  std::vector<std::thread> workers;
  for (int i = 0; i < num_threads; ++i) {
    workers.emplace_back([&]() {
      try {
        BoardDetector detector(targets, options.detector);
        for (size_t k = next++; k < tasks.size(); k = next++) {
          Task& t = tasks[k];
          cv::Mat gray;
          t.result = detector.DetectFile(t.path, 0, 0, &gray);
          t.width = gray.cols;
          t.height = gray.rows;
          if (options.on_image && !gray.empty()) {
            std::lock_guard<std::mutex> lock(callback_mutex);
            options.on_image(t.camera, t.path, gray, t.result);
          }
          progress.Tick();
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        worker_error = e.what();
        next = tasks.size();
      }
    });
  }
  for (auto& w : workers) w.join();
  if (!worker_error.empty()) throw std::runtime_error(worker_error);

  DatasetDetection out;
  out.num_threads_used = num_threads;
  out.cameras.resize(num_cameras);
  out.num_images.assign(num_cameras, 0);
  out.num_with_board.assign(num_cameras, 0);
  out.num_unreadable.assign(num_cameras, 0);
  out.num_corners.assign(num_cameras, 0);
  // A camera's size is the one most of its readable images have (ties: the smaller).
  std::vector<std::map<std::pair<int, int>, int>> sizes(num_cameras);
  for (const Task& t : tasks) {
    if (t.result.status != DetectionStatus::kImageUnreadable) sizes[t.camera][{t.width, t.height}]++;
  }
  for (int c = 0; c < num_cameras; ++c) {
    out.cameras[c].camera_name = dataset.cameras[c].name;
    int best = 0;
    for (const auto& [size, count] : sizes[c]) {
      if (count > best) {
        best = count;
        out.cameras[c].width = size.first;
        out.cameras[c].height = size.second;
      }
    }
  }
  for (Task& t : tasks) {
    CameraObservations& cam = out.cameras[t.camera];
    ++out.num_images[t.camera];
    if (t.result.status != DetectionStatus::kImageUnreadable &&
        (t.width != cam.width || t.height != cam.height)) {
      DetectionResult bad;
      bad.status = DetectionStatus::kImageUnreadable;
      bad.warnings.push_back("wrong size " + std::to_string(t.width) + "x" +
                             std::to_string(t.height) + " (the camera's other images are " +
                             std::to_string(cam.width) + "x" + std::to_string(cam.height) + ")");
      t.result = bad;
    }
    if (t.result.status == DetectionStatus::kImageUnreadable) {
      ++out.num_unreadable[t.camera];
      out.warnings.push_back("skipped " + t.path + ": " +
                             (t.result.warnings.empty() ? "unreadable" : t.result.warnings[0]) +
                             "; replace it with a good copy or delete it");
      continue;
    }
    FrameObservations f;
    f.frame_id = dataset.frames[t.frame].id;
    f.result = std::move(t.result);
    cam.frames.push_back(std::move(f));
  }
  for (auto& cam : out.cameras) {
    std::stable_sort(cam.frames.begin(), cam.frames.end(),
                     [](const FrameObservations& a, const FrameObservations& b) {
                       return NaturalLess(a.frame_id, b.frame_id);
                     });
  }
  for (const std::string& note : ResolveCheckerboardOrientations(targets, &out.cameras)) {
    out.warnings.push_back(note);
  }
  for (int c = 0; c < num_cameras; ++c) {
    for (const auto& f : out.cameras[c].frames) {
      if (f.result.status == DetectionStatus::kOk) ++out.num_with_board[c];
      out.num_corners[c] += f.result.NumCorners();
    }
  }
  for (const auto& s : dataset.skipped) out.warnings.push_back("skipped " + s.path + ": " + s.reason);
  return out;
}

}  // namespace rigcal
