#include "rigcal/detection/charuco_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>

#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>

#include "homography.h"
#include "rigcal/board/aruco_dictionary.h"
#include "rigcal/detection/corner_refinement.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

using internal::Apply;
using internal::Homography;

void CheckRange(double value, double lo, double hi, bool lo_open, const char* field) {
  const bool ok = (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    throw InputError("", std::string("charuco.") + field,
                     "is " + std::to_string(value) + "; expected a value in " +
                         (lo_open ? "(" : "[") + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

// OpenCV's own model of the board: marker corners and ids for refineDetectedMarkers.
cv::Ptr<cv::aruco::CharucoBoard> OpenCvBoard(const Board& board) {
  const CharucoParams& p = board.charuco();
  cv::Ptr<cv::aruco::CharucoBoard> b = cv::aruco::CharucoBoard::create(
      p.squares_x, p.squares_y, static_cast<float>(p.square_length),
      static_cast<float>(p.marker_length),
      cv::aruco::getPredefinedDictionary(FindArucoDictionary(p.dictionary)->opencv_id));
  for (int& id : b->ids) id += p.marker_id_offset;
  return b;
}

// Homographies (board plane, metres -> image) of the identified markers of `board`, by id.
std::map<int, Homography> MarkerHomographies(const Board& board,
                                             const std::vector<std::vector<cv::Point2f>>& corners,
                                             const std::vector<int>& ids) {
  std::map<int, Homography> views;
  for (size_t i = 0; i < ids.size(); ++i) {
    int col = 0, row = 0;
    if (!board.CharucoMarkerSquare(ids[i], &col, &row) || views.count(ids[i])) continue;
    const std::array<Eigen::Vector3d, 4> object = board.CharucoMarkerCorners(ids[i]);
    std::vector<Eigen::Vector2d> from, to;
    for (int k = 0; k < 4; ++k) {
      from.push_back(object[k].head<2>());
      to.emplace_back(corners[i][k].x, corners[i][k].y);
    }
    Homography H;
    if (internal::FitHomography(from, to, &H)) views[ids[i]] = H;
  }
  return views;
}

// Predicted pixel of the inner corner at square-grid point (gx, gy) and the image vectors
// to its neighbours along x and y, from the markers beside it. False when no marker
// beside it was seen or two disagree.
bool PredictCorner(const Board& board, const std::map<int, Homography>& views, int gx, int gy,
                   double max_disagreement, Eigen::Vector2d* pixel, Eigen::Vector2d* ex,
                   Eigen::Vector2d* ey) {
  const double L = board.charuco().square_length;
  const Eigen::Vector2d p(gx * L, gy * L);
  std::vector<std::array<Eigen::Vector2d, 3>> predictions;
  for (int dy = -1; dy <= 0; ++dy) {
    for (int dx = -1; dx <= 0; ++dx) {
      const int marker = board.CharucoMarkerAt(gx + dx, gy + dy);
      const auto it = views.find(marker);
      if (marker < 0 || it == views.end()) continue;
      const Eigen::Vector2d c = Apply(it->second, p);
      const Eigen::Vector2d ex = Apply(it->second, p + Eigen::Vector2d(L, 0)) - c;
      const Eigen::Vector2d ey = Apply(it->second, p + Eigen::Vector2d(0, L)) - c;
      if (!c.allFinite() || !ex.allFinite() || !ey.allFinite()) continue;
      predictions.push_back({c, ex, ey});
    }
  }
  if (predictions.empty()) return false;
  if (predictions.size() == 2) {
    const double side = std::min(predictions[0][1].norm(), predictions[0][2].norm());
    if ((predictions[0][0] - predictions[1][0]).norm() > max_disagreement * side) return false;
  }
  *pixel = *ex = *ey = Eigen::Vector2d::Zero();
  for (const auto& pr : predictions) {
    *pixel += pr[0] / predictions.size();
    *ex += pr[1] / predictions.size();
    *ey += pr[2] / predictions.size();
  }
  return true;
}

}  // namespace

void CharucoDetectorOptions::Check() const {
  CheckRange(refine_extent, 0.0, 0.5, true, "refine_extent");
  CheckRange(refine_margin_fraction, 0.0, 1.0, true, "refine_margin_fraction");
  CheckRange(refine_max_radius_px, 2.0, 1e6, false, "refine_max_radius_px");
  CheckRange(min_sigma_px, 0.0, 1e6, true, "min_sigma_px");
  CheckRange(max_prediction_disagreement, 0.0, 1.0, true, "max_prediction_disagreement");
  CheckRange(min_corners, 1, 1e9, false, "min_corners");
}

CharucoDetector::CharucoDetector(const TargetSet& targets, const CharucoDetectorOptions& options)
    : options_(options) {
  options_.Check();
  for (const Board& b : targets.boards()) {
    if (!b.IsCharuco()) continue;
    boards_.push_back(b);
    opencv_boards_.push_back(OpenCvBoard(b));
    dictionaries_.push_back(
        cv::aruco::getPredefinedDictionary(FindArucoDictionary(b.charuco().dictionary)->opencv_id));
  }
  RIGCAL_CHECK(!boards_.empty()) << "CharucoDetector needs a ChArUco board";
}

std::string ArucoDictionaryInImage(const cv::Mat& gray, int min_markers) {
  RIGCAL_CHECK(gray.type() == CV_8UC1) << "ArucoDictionaryInImage needs an 8-bit grey image";
  for (const char* name :
       {"DICT_4X4_50", "DICT_5X5_100", "DICT_6X6_250", "DICT_7X7_1000", "DICT_ARUCO_ORIGINAL"}) {
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(gray, cv::aruco::getPredefinedDictionary(FindArucoDictionary(name)->opencv_id),
                             corners, ids);
    if (static_cast<int>(ids.size()) >= min_markers) return name;
  }
  return "";
}

DetectionResult CharucoDetector::Detect(const cv::Mat& gray) const {
  RIGCAL_CHECK(gray.type() == CV_8UC1) << "CharucoDetector needs an 8-bit grey image";
  DetectionResult result;
  // One marker search per dictionary, shared by its boards.
  std::map<std::string, std::pair<std::vector<std::vector<cv::Point2f>>, std::vector<int>>> found;
  for (size_t i = 0; i < boards_.size(); ++i) {
    const Board& board = boards_[i];
    const std::string& name = board.charuco().dictionary;
    const bool searched = found.count(name) > 0;
    auto& [corners, ids] = found[name];
    if (!searched) {
      const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
      std::vector<std::vector<cv::Point2f>> rejected;
      try {
        cv::aruco::detectMarkers(gray, dictionaries_[i], corners, ids, params, rejected);
        for (size_t j = 0; j < boards_.size(); ++j) {
          if (boards_[j].charuco().dictionary != name) continue;
          cv::aruco::refineDetectedMarkers(gray, opencv_boards_[j], corners, ids, rejected);
        }
      } catch (const cv::Exception& e) {  // never seen; an image must not stop a dataset
        corners.clear();
        ids.clear();
        result.warnings.push_back("ArUco marker detection failed: " + std::string(e.what()));
      }
    }
    const std::map<int, Homography> views = MarkerHomographies(board, corners, ids);
    if (views.empty()) continue;
    const CharucoParams& p = board.charuco();
    CornerRefinementOptions ro;
    ro.model = CornerModel::kXJunction;
    ro.window_extent = options_.refine_extent;
    ro.cross_half_width = std::min(options_.refine_extent,
                                   options_.refine_margin_fraction * 0.5 *
                                       (p.square_length - p.marker_length) / p.square_length);
    ro.radius_px = options_.refine_max_radius_px;
    BoardObservation obs;
    obs.board_id = board.id();
    int failed = 0;
    for (int gy = p.squares_y - 1; gy >= 1; --gy) {  // ids ascend from the top row
      for (int gx = 1; gx < p.squares_x; ++gx) {
        Eigen::Vector2d pixel, ex, ey;
        if (!PredictCorner(board, views, gx, gy, options_.max_prediction_disagreement, &pixel,
                           &ex, &ey)) {
          ++failed;
          continue;
        }
        const CornerRefinementResult fit = RefineCorner(gray, pixel, ex, ey, ro);
        if (!fit.ok) {
          ++failed;
          continue;
        }
        CornerObservation co;
        co.corner_id = (p.squares_y - 1 - gy) * (p.squares_x - 1) + (gx - 1);  // board.h
        co.pixel = fit.pixel;
        co.point_in_board = board.CornerPoint(co.corner_id);
        co.sigma_px = std::max(fit.sigma_px, options_.min_sigma_px);
        obs.corners.push_back(co);
      }
    }
    result.num_tags += static_cast<int>(views.size());
    result.num_tags_rejected += failed;
    if (obs.NumCorners() < options_.min_corners) continue;
    result.boards.push_back(std::move(obs));
  }
  std::sort(result.boards.begin(), result.boards.end(),
            [](const BoardObservation& a, const BoardObservation& b) { return a.board_id < b.board_id; });
  result.status = result.boards.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
  return result;
}

}  // namespace rigcal
