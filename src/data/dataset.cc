#include "rigcal/data/dataset.h"

#include <algorithm>
#include <sstream>

namespace rigcal {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

const char* DatasetLayoutName(DatasetLayout layout) {
  switch (layout) {
    case DatasetLayout::kCameraFolders:
      return "camera folders (cam0, cam1, ...)";
    case DatasetLayout::kFlatPrefixed:
      return "one folder, images named PREFIX + number";
    case DatasetLayout::kOtherFolders:
      return "one subfolder per camera";
  }
  return "unknown";
}

int DatasetFrame::NumImages() const {
  return static_cast<int>(std::count_if(image_paths.begin(), image_paths.end(),
                                        [](const std::string& p) { return !p.empty(); }));
}

int Dataset::NumCompleteFrames() const {
  return static_cast<int>(std::count_if(frames.begin(), frames.end(), [&](const DatasetFrame& f) {
    return f.NumImages() == NumCameras();
  }));
}

std::string Dataset::Summary() const {
  constexpr size_t kMaxListed = 5;
  std::ostringstream out;
  out << "dataset " << root << ": " << DatasetLayoutName(layout) << ", " << cameras.size()
      << " camera(s), " << frames.size() << " frame(s), " << NumCompleteFrames()
      << " seen by every camera\n";
  for (size_t c = 0; c < cameras.size(); ++c) {
    const DatasetCamera& camera = cameras[c];
    out << "  cam" << c << " '" << camera.name << "' (" << camera.folder
        << "): " << camera.num_images << " image(s)";
    if (!camera.missing_frame_ids.empty()) {
      out << ", missing " << camera.missing_frame_ids.size() << " frame(s):";
      for (size_t i = 0; i < std::min(kMaxListed, camera.missing_frame_ids.size()); ++i) {
        out << " " << camera.missing_frame_ids[i];
      }
      if (camera.missing_frame_ids.size() > kMaxListed) out << " ...";
    }
    out << "\n";
  }
  out << "  target.yaml: " << (target_yaml_path.empty() ? "not in the folder" : target_yaml_path)
      << "\n";
  if (!skipped.empty()) {
    out << "  skipped " << skipped.size() << " file(s):\n";
    for (size_t i = 0; i < std::min(kMaxListed, skipped.size()); ++i) {
      out << "    " << skipped[i].path << ": " << skipped[i].reason << "\n";
    }
    if (skipped.size() > kMaxListed) out << "    ...\n";
  }
  return out.str();
}

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0;
  size_t j = 0;
  while (i < a.size() && j < b.size()) {
    if (IsDigit(a[i]) && IsDigit(b[j])) {
      size_t i_end = i;
      size_t j_end = j;
      while (i_end < a.size() && IsDigit(a[i_end])) ++i_end;
      while (j_end < b.size() && IsDigit(b[j_end])) ++j_end;
      // Compare the runs' values: skip leading zeros, then longer is larger.
      size_t i_start = i;
      size_t j_start = j;
      while (i_start + 1 < i_end && a[i_start] == '0') ++i_start;
      while (j_start + 1 < j_end && b[j_start] == '0') ++j_start;
      const size_t i_len = i_end - i_start;
      const size_t j_len = j_end - j_start;
      if (i_len != j_len) return i_len < j_len;
      const int order = a.compare(i_start, i_len, b, j_start, j_len);
      if (order != 0) return order < 0;
      i = i_end;
      j = j_end;
      continue;
    }
    const unsigned char ca = static_cast<unsigned char>(a[i]);
    const unsigned char cb = static_cast<unsigned char>(b[j]);
    if (ca != cb) return ca < cb;
    ++i;
    ++j;
  }
  if ((a.size() - i) != (b.size() - j)) return (a.size() - i) < (b.size() - j);
  return a < b;
}

}  // namespace rigcal
