// Discovery of a dataset folder's cameras and frames (README, "Conventions",
// "Dataset folder"). Only names are looked at; images are not opened, so an
// unreadable image is found here and reported later by whoever decodes it.
//
// Images are files with the extensions png, jpg, jpeg, pgm, ppm, bmp, tif,
// tiff (any letter case). Hidden files (name starting with '.') never count.
// The layout is chosen in this order:
//  1. Camera folders: subfolders named cam0, cam1, ... (cam + number without
//     leading zeros). They must be numbered contiguously from cam0. A camera
//     folder without images but with a `data/` subfolder of images (EuRoC's
//     cam0/data/) uses that subfolder. Frame id = file stem; images of
//     different cameras with the same stem form one frame. Other subfolders
//     and images directly in DIR are left out and listed in `skipped`.
//  2. Flat folder: images directly in DIR named PREFIX + number (left7.jpg,
//     right07.jpg, img_0012.png). One camera per prefix, cameras ordered
//     alphabetically by prefix (left = cam0, right = cam1); a camera's name is
//     its prefix ("cam<index>" when the prefix is empty, i.e. pure-number
//     names). Frame id = the number without leading zeros, so left07 and
//     right7 pair. Images with no trailing number (left.jpg) are skipped.
//     Subfolders are left out and listed in `skipped`.
//  3. Other subfolders: when DIR has neither cam<N> folders nor images, every
//     subfolder that directly contains images is one camera, ordered by name
//     (numeric-aware); frames pair by stem as in 1.
// Within one camera, two images with the same frame id (left7.jpg and
// left07.jpg, or a.png and a.jpg) keep the first name in sorted order; the
// other is skipped. Non-image files inside camera folders are skipped with
// the reason; non-image files directly in DIR (target.yaml, README, ...) are
// ignored silently.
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

// Finds the cameras and frames of the dataset folder `dir` (layouts above).
// Throws InputError naming the folder and the fix when `dir` does not exist,
// is not a folder or cannot be listed; when it holds no camera folders and no
// images; when camera folders are not numbered contiguously from cam0; and
// when a camera folder holds no images.
Dataset DiscoverDataset(const std::string& dir);

// Numeric-aware ordering of names: digit runs compare by value ("left2" <
// "left10"), other characters byte-wise; ties (e.g. "07" vs "7") break by
// plain string comparison, so the order is total.
bool NaturalLess(const std::string& a, const std::string& b);

}  // namespace rigcal
