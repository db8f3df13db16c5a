#include "detection_test_util.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/aruco/charuco.hpp>

#include "rigcal/board/aruco_dictionary.h"

namespace rigcal::testing {

std::string TestImagesDir(const std::string& name) {
  const std::string p = std::string(RIGCAL_TEST_IMAGES_DIR) + "/" + name;
  return std::filesystem::exists(p + "/target.yaml") ? p : "";
}

std::string SharedDataDir(const std::string& name) {
  const std::string p = std::string(RIGCAL_SHARED_DATA_DIR) + "/" + name;
  return std::filesystem::is_directory(p) ? p : "";
}

CornerTruth ReadCornerTruth(const std::string& path) {
  CornerTruth truth;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream s(line);
    std::string ts, cam, board, id, u, v;
    std::getline(s, ts, ',');
    std::getline(s, cam, ',');
    std::getline(s, board, ',');
    std::getline(s, id, ',');
    std::getline(s, u, ',');
    std::getline(s, v, ',');
    truth[{ts, std::stoi(cam)}][std::stoi(id)] = Eigen::Vector2d(std::stod(u), std::stod(v));
  }
  return truth;
}

double MatchStats::Rms() const { return matched ? std::sqrt(sum_sq / matched) : 0.0; }

void MatchStats::Add(const MatchStats& o) {
  expected += o.expected;
  found += o.found;
  wrong += o.wrong;
  matched += o.matched;
  sum_sq += o.sum_sq;
}

std::string MatchStats::ToString() const {
  std::ostringstream s;
  s << "recall " << Recall() << " (" << found << "/" << expected << "), wrong " << wrong << ", RMS "
    << Rms() << " px over " << matched << " corners";
  return s.str();
}

MatchStats Match(const TargetSet& targets, const std::map<int, Eigen::Vector2d>& truth,
                 const DetectionResult& result) {
  MatchStats m;
  std::map<int, Eigen::Vector2d> got;
  for (const auto& b : result.boards)
    for (const auto& c : b.corners) got[c.corner_id] = c.pixel;
  for (const Board& board : targets.boards()) {
    if (board.IsAprilGrid()) {
      for (int tag = board.FirstTagId(); tag <= board.LastTagId(); ++tag) {
        bool visible = true;
        for (int c : board.TagCornerIds(tag)) visible = visible && truth.count(c);
        if (!visible) continue;
        for (int c : board.TagCornerIds(tag)) {
          ++m.expected;
          m.found += got.count(c);
        }
      }
    } else {
      bool visible = true;
      for (const auto& [c, p] : board.corners()) visible = visible && truth.count(c);
      if (!visible) continue;
      for (const auto& [c, p] : board.corners()) {
        ++m.expected;
        m.found += got.count(c);
      }
    }
  }
  for (const auto& [id, px] : got) {
    auto it = truth.find(id);
    const double e = it == truth.end() ? 1e9 : (px - it->second).norm();
    if (e > 3.0) {
      ++m.wrong;
      continue;
    }
    ++m.matched;
    m.sum_sq += e * e;
  }
  return m;
}

std::map<int, Eigen::Vector2d> OpenCvCharucoCorners(const Board& board, const cv::Mat& gray,
                                                    bool unshift) {
  const CharucoParams& p = board.charuco();
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(FindArucoDictionary(p.dictionary)->opencv_id);
  const cv::Ptr<cv::aruco::CharucoBoard> cv_board = cv::aruco::CharucoBoard::create(
      p.squares_x, p.squares_y, static_cast<float>(p.square_length),
      static_cast<float>(p.marker_length), dictionary);
  std::vector<std::vector<cv::Point2f>> marker_corners;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(gray, dictionary, marker_corners, marker_ids);
  std::map<int, Eigen::Vector2d> out;
  if (marker_ids.empty()) return out;
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, gray, cv_board, corners, ids);
  const double shift = unshift ? 0.5 : 0.0;
  for (size_t i = 0; i < ids.size(); ++i) {
    out[ids[i]] = Eigen::Vector2d(corners[i].x - shift, corners[i].y - shift);
  }
  return out;
}

}  // namespace rigcal::testing
