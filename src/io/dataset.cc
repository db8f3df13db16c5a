#include "rigcal/io/dataset.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <sstream>
#include <system_error>
#include <utility>

#include "rigcal/util/error.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;

const char* const kImageExtensions = "png, jpg, jpeg, pgm, ppm, bmp, tif, tiff";
const char* const kLayoutHelp =
    "expected camera subfolders cam0/, cam1/, ... holding images, or images named PREFIX + "
    "number (left1.jpg, right1.jpg) directly in the folder";

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

bool IsImage(const fs::path& path) {
  static const char* const kExtensions[] = {".png", ".jpg", ".jpeg", ".pgm",
                                            ".ppm", ".bmp", ".tif",  ".tiff"};
  const std::string ext = Lower(path.extension().string());
  return std::any_of(std::begin(kExtensions), std::end(kExtensions),
                     [&](const char* e) { return ext == e; });
}

bool IsHidden(const fs::path& path) {
  const std::string name = path.filename().string();
  return !name.empty() && name[0] == '.';
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

struct Listing {
  std::vector<fs::path> files;    // regular files (symlinks followed), natural order
  std::vector<fs::path> folders;  // sub-folders, natural order
  // Image-named entries that cannot be opened (dangling symlinks, symlink loops), with why.
  std::vector<std::pair<fs::path, std::string>> broken;
};

Listing ListFolder(const fs::path& dir) {
  Listing listing;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  const auto fail = [&](const std::error_code& error) {
    throw InputError(dir.string(), "",
                     "cannot list the folder (" + error.message() + "); check its permissions");
  };
  if (ec) fail(ec);
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) fail(ec);
    std::error_code status_ec;
    const fs::file_status status = fs::status(it->path(), status_ec);
    if (status_ec) {  // a dangling symlink, a symlink loop and the like
      if (IsImage(it->path()) && !IsHidden(it->path())) {
        listing.broken.emplace_back(it->path(), "cannot be opened (" + status_ec.message() +
                                                    "); fix or remove the link");
      }
      continue;
    }
    if (fs::is_directory(status)) listing.folders.push_back(it->path());
    if (fs::is_regular_file(status)) listing.files.push_back(it->path());
  }
  if (ec) fail(ec);
  const auto by_name = [](const fs::path& a, const fs::path& b) {
    return NaturalLess(a.filename().string(), b.filename().string());
  };
  std::sort(listing.files.begin(), listing.files.end(), by_name);
  std::sort(listing.folders.begin(), listing.folders.end(), by_name);
  return listing;
}

bool HasImages(const Listing& listing) {
  return std::any_of(listing.files.begin(), listing.files.end(),
                     [](const fs::path& p) { return IsImage(p) && !IsHidden(p); });
}

// cam<N> with N a number without leading zeros, else -1.
long CameraFolderNumber(const std::string& name) {
  if (name.size() < 4 || name.size() > 9 || name.compare(0, 3, "cam") != 0) return -1;
  const std::string digits = name.substr(3);
  if (!std::all_of(digits.begin(), digits.end(), IsDigit)) return -1;
  if (digits.size() > 1 && digits[0] == '0') return -1;
  return std::stol(digits);
}

// Images of one camera keyed by frame id; `frames` gathers all cameras.
using FrameTable = std::map<std::string, std::vector<std::string>, NaturalOrder>;

class DatasetBuilder {
 public:
  explicit DatasetBuilder(Dataset* dataset) : dataset_(dataset) {}

  void Skip(const fs::path& path, const std::string& reason) {
    dataset_->skipped.push_back({path.string(), reason});
  }

  size_t NumCameras() const { return dataset_->cameras.size(); }

  size_t AddCamera(DatasetCamera camera) {
    dataset_->cameras.push_back(std::move(camera));
    return dataset_->cameras.size() - 1;
  }

  // Adds an image of camera `cam` to frame `frame_id`; a second image for the
  // same (camera, frame) is skipped.
  void AddImage(size_t cam, const std::string& frame_id, const fs::path& path) {
    std::vector<std::string>& paths = frames_[frame_id];
    paths.resize(std::max(paths.size(), cam + 1));
    if (!paths[cam].empty()) {
      Skip(path, "same frame id '" + frame_id + "' as " + fs::path(paths[cam]).filename().string() +
                     " of the same camera");
      return;
    }
    paths[cam] = path.string();
    ++dataset_->cameras[cam].num_images;
  }

  // Adds every image of `folder` as camera `cam`, frame id = stem; other files
  // are skipped with a reason.
  void AddCameraFolder(size_t cam, const Listing& listing) {
    for (const auto& [file, reason] : listing.broken) Skip(file, reason);
    for (const fs::path& file : listing.files) {
      if (IsHidden(file)) {
        if (IsImage(file)) Skip(file, "hidden file");
        continue;
      }
      if (!IsImage(file)) {
        Skip(file, "not an image (extension '" + file.extension().string() + "'; expected " +
                       kImageExtensions + ")");
        continue;
      }
      AddImage(cam, file.stem().string(), file);
    }
  }

  void Finish() {
    const size_t num_cameras = dataset_->cameras.size();
    for (auto& [id, paths] : frames_) {
      paths.resize(num_cameras);
      for (size_t c = 0; c < num_cameras; ++c) {
        if (paths[c].empty()) dataset_->cameras[c].missing_frame_ids.push_back(id);
      }
      dataset_->frames.push_back({id, std::move(paths)});
    }
    std::sort(
        dataset_->skipped.begin(), dataset_->skipped.end(),
        [](const SkippedFile& a, const SkippedFile& b) { return NaturalLess(a.path, b.path); });
  }

 private:
  Dataset* dataset_;
  FrameTable frames_;
};

// A camera folder's listing; uses its data/ subfolder (EuRoC) when the folder
// itself holds no images.
Listing CameraListing(const fs::path& folder, fs::path* image_folder) {
  Listing listing = ListFolder(folder);
  *image_folder = folder;
  if (!HasImages(listing)) {
    const fs::path data = folder / "data";
    std::error_code ec;
    if (fs::is_directory(data, ec)) {
      Listing data_listing = ListFolder(data);
      if (HasImages(data_listing)) {
        *image_folder = data;
        return data_listing;
      }
    }
    throw InputError(folder.string(), "",
                     std::string("camera folder holds no images (") + kImageExtensions +
                         "); put the camera's images in it, or remove the folder");
  }
  return listing;
}

void DiscoverCameraFolders(const fs::path& root, const Listing& top,
                           const std::map<long, fs::path>& cam_folders, DatasetBuilder* builder) {
  long expected = 0;
  for (const auto& [number, folder] : cam_folders) {
    if (number != expected) {
      throw InputError(folder.string(), "",
                       "camera folder cam" + std::to_string(number) + " exists but cam" +
                           std::to_string(expected) + " does not; number the camera folders " +
                           "contiguously from cam0 (" + root.string() + ")");
    }
    ++expected;
    fs::path image_folder;
    const Listing listing = CameraListing(folder, &image_folder);
    DatasetCamera camera;
    camera.name = folder.filename().string();
    camera.folder = image_folder.string();
    builder->AddCameraFolder(builder->AddCamera(camera), listing);
  }
  for (const fs::path& folder : top.folders) {
    // A folder of images that is not named cam<N> is probably a misnamed
    // camera: say so. Folders without images (groundtruth/, an earlier
    // --out folder) are no concern of the dataset and are left alone.
    if (CameraFolderNumber(folder.filename().string()) < 0 && HasImages(ListFolder(folder))) {
      builder->Skip(folder, "folder of images is not a camera folder (cam0, cam1, ...); "
                            "rename it camN to use it");
    }
  }
  for (const fs::path& file : top.files) {
    if (IsImage(file) && !IsHidden(file)) {
      builder->Skip(file, "image outside the camera folders cam0/, cam1/, ...");
    }
  }
}

void DiscoverFlat(const fs::path& root, const Listing& top, DatasetBuilder* builder) {
  struct Image {
    fs::path path;
    std::string number;
  };
  std::map<std::string, std::vector<Image>> by_prefix;  // std::string order = alphabetical
  for (const fs::path& file : top.files) {
    if (!IsImage(file)) continue;
    if (IsHidden(file)) {
      builder->Skip(file, "hidden file");
      continue;
    }
    const std::string stem = file.stem().string();
    size_t start = stem.size();
    while (start > 0 && IsDigit(stem[start - 1])) --start;
    if (start == stem.size()) {
      builder->Skip(file,
                    "no number at the end of the name (expected PREFIX + number, e.g. "
                    "left7.jpg)");
      continue;
    }
    std::string number = stem.substr(start);
    number.erase(0, std::min(number.find_first_not_of('0'), number.size() - 1));
    by_prefix[stem.substr(0, start)].push_back({file, number});
  }
  if (by_prefix.empty()) {
    throw InputError(root.string(), "",
                     "no image name ends with a frame number; rename the images PREFIX + number "
                     "(left1.jpg, right1.jpg), or put each camera's images in cam0/, cam1/, ...");
  }
  for (const auto& [prefix, images] : by_prefix) {
    DatasetCamera camera;
    camera.prefix = prefix;
    camera.folder = root.string();
    camera.name = prefix.empty() ? "cam" + std::to_string(builder->NumCameras()) : prefix;
    const size_t cam = builder->AddCamera(camera);
    for (const Image& image : images) builder->AddImage(cam, image.number, image.path);
  }
  for (const fs::path& folder : top.folders) {
    builder->Skip(folder, "folder left out: the images directly in the dataset folder are used");
  }
}

void DiscoverOtherFolders(const Listing& top, DatasetBuilder* builder) {
  for (const fs::path& folder : top.folders) {
    const Listing listing = ListFolder(folder);
    if (!HasImages(listing)) {
      builder->Skip(folder, "folder holds no images");
      continue;
    }
    DatasetCamera camera;
    camera.name = folder.filename().string();
    camera.folder = folder.string();
    builder->AddCameraFolder(builder->AddCamera(camera), listing);
  }
}

}  // namespace

Dataset DiscoverDataset(const std::string& dir) {
  const fs::path root(dir);
  std::error_code ec;
  const fs::file_status status = fs::status(root, ec);
  if (dir.empty() || !fs::exists(status)) {
    throw InputError(
        dir, "",
        std::string("dataset folder does not exist; check the path (") + kLayoutHelp + ")");
  }
  if (!fs::is_directory(status)) {
    throw InputError(dir, "",
                     "is not a folder; give the dataset folder that holds cam0/, cam1/, ... or "
                     "the images, not a file");
  }
  Dataset dataset;
  dataset.root = dir;
  DatasetBuilder builder(&dataset);
  const Listing top = ListFolder(root);

  std::map<long, fs::path> cam_folders;
  for (const fs::path& folder : top.folders) {
    const long number = CameraFolderNumber(folder.filename().string());
    if (number >= 0) cam_folders[number] = folder;
  }
  if (!cam_folders.empty()) {
    dataset.layout = DatasetLayout::kCameraFolders;
    DiscoverCameraFolders(root, top, cam_folders, &builder);
  } else if (HasImages(top)) {
    dataset.layout = DatasetLayout::kFlatPrefixed;
    DiscoverFlat(root, top, &builder);
  } else {
    dataset.layout = DatasetLayout::kOtherFolders;
    DiscoverOtherFolders(top, &builder);
    if (builder.NumCameras() == 0) {
      throw InputError(dir, "",
                       std::string("no images found; ") + kLayoutHelp + " (extensions " +
                           kImageExtensions + ")");
    }
  }
  builder.Finish();

  const fs::path target = root / "target.yaml";
  if (fs::is_regular_file(target, ec)) dataset.target_yaml_path = target.string();
  return dataset;
}

}  // namespace rigcal
