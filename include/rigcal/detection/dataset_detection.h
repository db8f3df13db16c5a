// Detection over a whole dataset, in parallel over images: the step shared by
// `rigcal detect` and `rigcal calibrate`.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "rigcal/board/board.h"
#include "rigcal/detection/board_detector.h"
#include "rigcal/detection/observation.h"
#include "rigcal/io/dataset.h"

namespace rigcal {

struct DatasetDetectionOptions {
  DetectorOptions detector;
  int num_threads = 0;  // 0: all cores
  // Progress on stderr: a redrawn bar on a terminal, a line per 10% otherwise.
  bool show_progress = true;
  std::string progress_label = "detect";
  // Called (from a worker thread, serialised) for every image after
  // detection, e.g. to draw annotated images. May be empty.
  std::function<void(int camera, const std::string& path, const cv::Mat& gray,
                     const DetectionResult& result)>
      on_image;
  void Check() const;  // InputError for num_threads < 0, and detector.Check()
};

struct DatasetDetection {
  // One per dataset camera, in order; frames sorted by id (NaturalLess). The
  // camera's size is the one most of its readable images have; images of
  // another size are skipped as unreadable.
  std::vector<CameraObservations> cameras;
  // Per camera: images, images with a board, corners, unreadable images.
  std::vector<int> num_images, num_with_board, num_unreadable;
  std::vector<long> num_corners;
  // "skipped PATH: reason" for every unreadable image and every file the
  // dataset discovery left out; notes of ResolveCheckerboardOrientations.
  std::vector<std::string> warnings;
  int num_threads_used = 1;
};

// Detects every board of `targets` in every image of `dataset`. Unreadable
// images (empty, truncated, not an image, wrong size) are skipped and listed
// in warnings, never thrown. Deterministic: the result does not depend on
// the thread count. Throws InputError for bad options.
DatasetDetection DetectDataset(const Dataset& dataset, const TargetSet& targets,
                               const DatasetDetectionOptions& options = DatasetDetectionOptions());

}  // namespace rigcal
