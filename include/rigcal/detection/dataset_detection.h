// Detection over a whole dataset, in parallel over images: the step shared by
// `rigcal detect` and `rigcal calibrate`.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "rigcal/board/board.h"
#include "rigcal/detection/board_detector.h"
#include "rigcal/data/observation.h"
#include "rigcal/data/dataset.h"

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

// A quick look at a few images before the whole dataset is detected, so that a target file
// that does not describe the printed board fails in seconds instead of after every image.
// Up to `max_images` readable images, spread evenly over the frames and the cameras, are
// checked for the target's boards (AprilGrids: the detector; checkerboards: OpenCV's classic
// search with its fast pre-check, not the whole cascade, which takes seconds on an image
// without the pattern) and, when none is found, for what they show instead: the target's
// AprilGrids with the other tag border width (tagBorderBits 1 or 2), or, for a target without
// AprilGrids, AprilTag tag36h11 markers of either border width.
struct TargetProbe {
  int num_probed = 0;          // readable probe images
  int num_with_target = 0;     // probe images that show the target's boards
  int num_with_tags = 0;       // probe images with AprilTag markers (checked only when needed)
  // Probe images with ArUco markers (checked only when neither target nor tags were seen),
  // and the dictionary found in the first of them.
  int num_with_aruco = 0;
  std::string aruco_dictionary;
  // Probe images that show the target's AprilGrids with the other tag border width, and
  // that width (1 or 2; 0 when none does).
  int num_with_other_border = 0;
  int other_border_bits = 0;
  std::string example_path;    // a probe image (for messages)
  // What the images seem to show instead of the target, e.g. "AprilTag tag36h11 markers
  // (an AprilGrid?) in 8 of 8 images", or empty when they show the target or nothing known.
  std::string seen_instead;
  bool TargetMissing() const { return num_probed > 0 && num_with_target == 0; }
};
TargetProbe ProbeTarget(const Dataset& dataset, const TargetSet& targets,
                        const DetectorOptions& options, int max_images = 8, int num_threads = 0);

// Throws InputError naming `target_file` and its target_type when the probe found none of the
// target's boards but something else (TargetProbe::seen_instead); returns otherwise.
void ThrowIfWrongTarget(const TargetProbe& probe, const TargetSet& targets,
                        const std::string& target_file);

}  // namespace rigcal
