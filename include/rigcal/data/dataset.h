// A dataset's cameras and frames as plain data (what DiscoverDataset in
// io/dataset.h finds on disk and the detectors read), and the order of frame
// ids: numeric-aware, so "2" < "10" and equal-length timestamps sort in time.
// Frame ids are image stems (README, "Conventions"); every per-frame list in
// rigcal is sorted by NaturalLess.
#pragma once

#include <string>
#include <vector>

namespace rigcal {

enum class DatasetLayout {
  kCameraFolders,  // DIR/cam0, DIR/cam1, ...
  kFlatPrefixed,   // DIR/left1.jpg, DIR/right1.jpg, ...
  kOtherFolders,   // DIR/left/, DIR/right/, ... (no cam<N> folders)
};

// "camera folders (cam0, cam1, ...)" and similar, for messages.
const char* DatasetLayoutName(DatasetLayout layout);

struct DatasetCamera {
  std::string name;    // "cam0" (layouts 1, 3: the folder's name), or the prefix ("left")
  std::string folder;  // folder holding its images
  std::string prefix;  // kFlatPrefixed only: the file-name prefix, else empty
  int num_images = 0;
  // Ids of frames that other cameras have and this one lacks (sorted as frames).
  std::vector<std::string> missing_frame_ids;
};

struct DatasetFrame {
  std::string id;  // stem (layouts 1, 3) or the number without leading zeros (layout 2)
  // One entry per camera (same order as Dataset::cameras): the image path, or
  // empty when that camera has no image for this frame.
  std::vector<std::string> image_paths;

  bool HasImage(size_t camera_index) const {
    return camera_index < image_paths.size() && !image_paths[camera_index].empty();
  }
  int NumImages() const;
};

struct SkippedFile {
  std::string path;
  std::string reason;  // e.g. "no number at the end of the name (expected PREFIX + number)"
};

struct Dataset {
  std::string root;  // the folder given to DiscoverDataset
  DatasetLayout layout = DatasetLayout::kCameraFolders;
  std::vector<DatasetCamera> cameras;
  // Frames sorted by id, numeric-aware (NaturalLess): "2" < "10", and equal-length
  // timestamps in time order.
  std::vector<DatasetFrame> frames;
  std::vector<SkippedFile> skipped;  // sorted by path
  // DIR/target.yaml when it exists, else empty.
  std::string target_yaml_path;

  int NumCameras() const { return static_cast<int>(cameras.size()); }
  // Number of frames where every camera has an image.
  int NumCompleteFrames() const;
  // Human-readable multi-line summary: layout, cameras with image counts,
  // frames, frames missing per camera (first few ids), skipped files.
  std::string Summary() const;
};

// Numeric-aware ordering of names: digit runs compare by value ("left2" <
// "left10"), other characters byte-wise; ties (e.g. "07" vs "7") break by
// plain string comparison, so the order is total.
bool NaturalLess(const std::string& a, const std::string& b);

// NaturalLess as a comparator type, for std::map and std::set.
struct NaturalOrder {
  bool operator()(const std::string& a, const std::string& b) const { return NaturalLess(a, b); }
};

}  // namespace rigcal
