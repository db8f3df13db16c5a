#include "rigcal/detection/dataset_detection.h"

#include <algorithm>
#include <map>
#include <mutex>

#include <opencv2/calib3d.hpp>

#include "rigcal/board/aruco_dictionary.h"
#include "rigcal/detection/checkerboard_detector.h"
#include "rigcal/util/error.h"
#include "rigcal/util/option_names.h"
#include "rigcal/util/parallel.h"
#include "rigcal/util/progress.h"

namespace rigcal {
namespace {

struct Task {
  int camera = 0;
  int frame = 0;
  std::string path;
  DetectionResult result;
  int width = 0, height = 0;
};

}  // namespace

void DatasetDetectionOptions::Check() const {
  if (num_threads < 0) {
    throw InputError("", OptionName("DatasetDetectionOptions::num_threads"),
                     "is " + std::to_string(num_threads) + "; must be >= 0");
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
  const int num_tasks = static_cast<int>(tasks.size());
  const int num_threads = ThreadsFor(num_tasks, options.num_threads);
  Progress progress(options.progress_label, num_tasks, "images", options.show_progress);
  std::mutex callback_mutex;
  // One detector per thread (it keeps the AprilTag detector and its buffers).
  ParallelForWithState(
      num_tasks, num_threads, [&] { return BoardDetector(targets, options.detector); },
      [&](BoardDetector& detector, int k) {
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
      });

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

namespace {

// An AprilGrid with every tag36h11 id (24 x 24 tags): finds the markers of any grid.
TargetSet AnyTagsTarget(int border_bits) {
  AprilGridParams params;
  params.tag_rows = params.tag_cols = 24;
  params.tag_border_bits = border_bits;
  return TargetSet({MakeAprilGrid(params)});
}

}  // namespace

TargetProbe ProbeTarget(const Dataset& dataset, const TargetSet& targets,
                        const DetectorOptions& options, int max_images, int num_threads) {
  // Candidate images: every (frame, camera) in frame order, sampled evenly.
  std::vector<std::string> all, paths;
  for (const DatasetFrame& f : dataset.frames) {
    for (int c = 0; c < dataset.NumCameras(); ++c) {
      if (f.HasImage(c)) all.push_back(f.image_paths[c]);
    }
  }
  const int wanted = std::min<int>(max_images, static_cast<int>(all.size()));
  for (int k = 0; k < wanted; ++k) {
    paths.push_back(all[static_cast<size_t>((static_cast<long long>(k) * all.size()) / wanted)]);
  }
  // AprilGrids, ChArUco boards and circle grids through the detector (without the target's
  // checkerboards: their full corner search is the slow part this probe avoids),
  // checkerboards through the quick search below.
  std::vector<Board> aprilgrids, others;
  std::vector<cv::Size> checkerboards;
  for (const Board& b : targets.boards()) {
    if (b.IsAprilGrid()) aprilgrids.push_back(b);
    if (b.IsCharuco() || b.IsCircleGrid()) others.push_back(b);
    if (b.IsCheckerboard()) checkerboards.emplace_back(b.Cols(), b.Rows());
  }
  const TargetSet other_targets = others.empty() ? TargetSet() : TargetSet(others);
  const bool has_aprilgrid = !aprilgrids.empty();
  const TargetSet aprilgrid_targets = has_aprilgrid ? TargetSet(aprilgrids) : TargetSet();
  // The same AprilGrids with the other tag border (1 bit: stock AprilTag; 2: Kalibr), the
  // commonest way a target.yaml misdescribes a printed grid.
  const int border_bits = has_aprilgrid && options.aprilgrid.border_bits == 0
                              ? aprilgrids.front().aprilgrid().tag_border_bits
                              : options.aprilgrid.border_bits;
  std::vector<Board> flipped;
  for (const Board& b : aprilgrids) {
    AprilGridParams params = b.aprilgrid();
    params.tag_border_bits = 3 - border_bits;
    flipped.push_back(MakeAprilGrid(params, b.id()));
  }
  DetectorOptions flipped_options = options;
  flipped_options.aprilgrid.border_bits = 0;  // the flipped boards' own
  const TargetSet flipped_targets = has_aprilgrid ? TargetSet(flipped) : TargetSet();
  struct Outcome {
    bool readable = false, target = false, tags = false, other_border = false;
    std::string aruco;  // an ArUco dictionary seen
  };
  std::vector<Outcome> outcomes(paths.size());
  ParallelFor(static_cast<int>(paths.size()), num_threads, [&](int i) {
    cv::Mat gray;
    std::string problem;
    if (!ReadGrayImage(paths[i], &gray, &problem, options.max_image_pixels)) return;
    Outcome& o = outcomes[i];
    o.readable = true;
    if (has_aprilgrid) {
      o.target = !BoardDetector(aprilgrid_targets, options).Detect(gray).boards.empty();
    }
    if (!o.target && !others.empty()) {
      o.target = !BoardDetector(other_targets, options).Detect(gray).boards.empty();
    }
    for (const cv::Size& size : checkerboards) {
      // The classic search behind its quick pre-check: ~0.2 s on an image without the
      // pattern (the pre-check alone passes on AprilGrids, whose corner squares look
      // like a checkerboard).
      std::vector<cv::Point2f> corners;
      if (!o.target &&
          cv::findChessboardCorners(gray, size, corners,
                                    cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE |
                                        cv::CALIB_CB_FAST_CHECK)) {
        o.target = true;
      }
    }
    if (o.target) return;
    if (has_aprilgrid) {
      o.other_border = !BoardDetector(flipped_targets, flipped_options).Detect(gray).boards.empty();
      if (o.other_border) return;
    } else {
      for (int bits : {2, 1}) {
        BoardDetector tags(AnyTagsTarget(bits), options);
        const DetectionResult r = tags.Detect(gray);
        if (r.num_tags + r.num_tags_rejected >= 4) {
          o.tags = true;
          return;
        }
      }
    }
    o.aruco = ArucoDictionaryInImage(gray);
  });
  TargetProbe probe;
  for (size_t i = 0; i < paths.size(); ++i) {
    if (!outcomes[i].readable) continue;
    if (probe.example_path.empty()) probe.example_path = paths[i];
    ++probe.num_probed;
    probe.num_with_target += outcomes[i].target;
    probe.num_with_tags += outcomes[i].tags;
    probe.num_with_other_border += outcomes[i].other_border;
    if (!outcomes[i].aruco.empty()) {
      ++probe.num_with_aruco;
      if (probe.aruco_dictionary.empty()) probe.aruco_dictionary = outcomes[i].aruco;
    }
  }
  if (probe.TargetMissing() && probe.num_with_other_border > 0) {
    probe.other_border_bits = 3 - border_bits;
    probe.seen_instead = "the AprilGrid with " + std::to_string(probe.other_border_bits) +
                         "-bit tag borders in " + std::to_string(probe.num_with_other_border) +
                         " of " + std::to_string(probe.num_probed) + " images";
  }
  // ArUco markers of a ChArUco target's own dictionary family say nothing about the target
  // file's dictionary (the board may be too small or blurred in these images, or its squares
  // miscounted): no verdict then.
  bool own_family = false;
  for (const Board& b : targets.boards()) {
    own_family = own_family || (b.IsCharuco() && !probe.aruco_dictionary.empty() &&
                                ArucoDictionaryFamily(b.charuco().dictionary) ==
                                    ArucoDictionaryFamily(probe.aruco_dictionary));
  }
  if (probe.TargetMissing() && probe.num_with_other_border == 0 && probe.num_with_tags == 0 &&
      probe.num_with_aruco > 0 && !own_family) {
    probe.seen_instead = "ArUco markers of " + probe.aruco_dictionary + " (a ChArUco board?) in " +
                         std::to_string(probe.num_with_aruco) + " of " +
                         std::to_string(probe.num_probed) + " images";
  }
  if (probe.TargetMissing() && probe.num_with_other_border == 0 && probe.num_with_tags > 0) {
    probe.seen_instead = "AprilTag tag36h11 markers (an AprilGrid?) in " +
                         std::to_string(probe.num_with_tags) + " of " +
                         std::to_string(probe.num_probed) + " images";
  }
  return probe;
}

void ThrowIfWrongTarget(const TargetProbe& probe, const TargetSet& targets,
                        const std::string& target_file) {
  if (!probe.TargetMissing() || probe.seen_instead.empty()) return;
  std::string described;
  for (const Board& b : targets.boards()) {
    if (b.IsCharuco() || b.IsCircleGrid() || b.IsPointSet()) {
      described += std::string(described.empty() ? "" : ", ") + "a " + BoardTypeName(b.type()) +
                   " board";
      continue;
    }
    if (!b.IsCheckerboard()) {
      described += (described.empty() ? "" : ", ") + std::string("an AprilGrid");
      if (probe.other_border_bits > 0) {
        described += " with " + std::to_string(3 - probe.other_border_bits) + "-bit tag borders";
      }
      continue;
    }
    const std::string size = std::to_string(b.Cols()) + "x" + std::to_string(b.Rows());
    // "an 8x6", "an 11x8", "an 18x..." (eight, eleven, eighteen), else "a".
    const bool vowel = size[0] == '8' || size.rfind("11", 0) == 0 || size.rfind("18", 0) == 0;
    described += std::string(described.empty() ? "" : ", ") + (vowel ? "an " : "a ") + size +
                 " checkerboard";
  }
  const std::string prefix = "describes " + described + ", but none of " +
                             std::to_string(probe.num_probed) + " sample images (e.g. " +
                             probe.example_path + ") shows it; they show " + probe.seen_instead;
  if (probe.other_border_bits > 0) {
    const std::string bits = std::to_string(probe.other_border_bits);
    throw InputError(target_file, "tagBorderBits",
                     prefix + "; set tagBorderBits: " + bits + " in the target file (or pass "
                              "--tag-border " + bits + ")");
  }
  if (probe.num_with_aruco > 0 && probe.num_with_tags == 0) {
    bool charuco = false;
    for (const Board& b : targets.boards()) charuco = charuco || b.IsCharuco();
    throw InputError(target_file, charuco ? "dictionary" : "target_type",
                     prefix + (charuco ? "; set dictionary: " + probe.aruco_dictionary +
                                             " (and check squaresX, squaresY)"
                                       : "; describe the printed board: target_type: 'charuco' "
                                         "with dictionary: " +
                                             probe.aruco_dictionary +
                                             ", squaresX, squaresY, squareLength, markerLength"));
  }
  // Tags of either border width on a target without AprilGrids (a checkerboard target).
  throw InputError(target_file, "target_type",
                   prefix + "; describe the printed board (rigcal board TARGET.yaml shows what "
                            "the file describes; for an AprilGrid of stock 1-bit-border tags "
                            "set tagBorderBits: 1)");
}

}  // namespace rigcal
