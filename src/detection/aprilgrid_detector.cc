#include "rigcal/detection/aprilgrid_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "homography.h"
#include "quad_candidates.h"
#include "rigcal/detection/corner_refinement.h"
#include "rigcal/util/error.h"
#include "tag_decoder.h"
#include "tag_family.h"

namespace rigcal {
namespace {

using internal::Homography;
using Quad = std::array<Eigen::Vector2d, 4>;

// One tag of one board in the image.
struct TagEstimate {
  int tag_id = -1;  // with the board's offset
  Quad corners;     // corner k = 0..3 (board.h order), pixels
  std::array<bool, 4> refined{{false, false, false, false}};
  std::array<double, 4> sigma{{0, 0, 0, 0}};
  std::array<bool, 4> dropped{{false, false, false, false}};
  bool predicted = false;

  double MinSide() const {
    double s = 1e18;
    for (int k = 0; k < 4; ++k) s = std::min(s, (corners[(k + 1) % 4] - corners[k]).norm());
    return s;
  }
  double MeanSide() const {
    double s = 0;
    for (int k = 0; k < 4; ++k) s += (corners[(k + 1) % 4] - corners[k]).norm();
    return s / 4;
  }
};

Eigen::Vector2d BoardXY(const Board& board, int corner_id) {
  return board.CornerPoint(corner_id).head<2>();
}

bool FitTags(const Board& board, const std::vector<const TagEstimate*>& tags, Homography* h) {
  std::vector<Eigen::Vector2d> from, to;
  for (const TagEstimate* t : tags) {
    const auto ids = board.TagCornerIds(t->tag_id);
    for (int k = 0; k < 4; ++k) {
      if (t->dropped[k]) continue;
      from.push_back(BoardXY(board, ids[k]));
      to.push_back(t->corners[k]);
    }
  }
  return internal::FitHomography(from, to, h);
}

// Largest residual of one homography fitted to the corners of tags a and b.
double JointFitError(const Board& board, const TagEstimate& a, const TagEstimate& b) {
  std::array<Eigen::Vector2d, 8> from, to;
  int n = 0;
  for (const TagEstimate* t : {&a, &b}) {
    const auto ids = board.TagCornerIds(t->tag_id);
    for (int k = 0; k < 4; ++k, ++n) {
      from[n] = BoardXY(board, ids[k]);
      to[n] = t->corners[k];
    }
  }
  Homography h;
  if (!internal::FitHomography(from.data(), to.data(), nullptr, n, &h)) return 1e18;
  double e = 0.0;
  for (int i = 0; i < n; ++i) e = std::max(e, (internal::Apply(h, from[i]) - to[i]).norm());
  return e;
}

}  // namespace

void AprilGridDetectorOptions::Check() const {
  auto fail = [](const char* name, double value, const char* what) {
    std::ostringstream s;
    s << "is " << value << "; must be " << what;
    throw InputError("", std::string("aprilgrid.") + name, s.str());
  };
  if (border_bits < 0 || border_bits > 2) fail("border_bits", border_bits, "0 (from the board), 1 or 2");
  if (max_seed_hamming < 0 || max_seed_hamming > 3) fail("max_seed_hamming", max_seed_hamming, "in 0..3");
  if (max_predicted_hamming < 0 || max_predicted_hamming > 5)
    fail("max_predicted_hamming", max_predicted_hamming, "in 0..5");
  if (!(min_tag_size_px >= 4.0)) fail("min_tag_size_px", min_tag_size_px, ">= 4");
  if (!(min_contrast >= 1.0)) fail("min_contrast", min_contrast, ">= 1");
  if (!(homography_tolerance_px > 0.0)) fail("homography_tolerance_px", homography_tolerance_px, "> 0");
  if (!(homography_tolerance_rel > 0.0 && homography_tolerance_rel <= 1.0))
    fail("homography_tolerance_rel", homography_tolerance_rel, "in (0, 1]");
  if (!(refine_radius_rel >= 0.0 && refine_radius_rel <= 0.5))
    fail("refine_radius_rel", refine_radius_rel, "in [0, 0.5]");
  if (!(min_sigma_px > 0.0)) fail("min_sigma_px", min_sigma_px, "> 0");
  if (!(apriltag_decimate >= 1.0)) fail("apriltag_decimate", apriltag_decimate, ">= 1");
}

// The pipeline for the AprilGrids of one tag border width.
struct GridPipeline {
  TargetSet targets;  // AprilGrids with options.border_bits
  AprilGridDetectorOptions options;
  std::unique_ptr<internal::ApriltagDetector> apriltag;

  bool UseApriltag() const {
    return options.seeds == SeedSource::kApriltag ||
           (options.seeds == SeedSource::kAuto && options.border_bits == 1);
  }

  std::vector<TagEstimate> FindSeeds(const cv::Mat& gray) {
    std::vector<TagEstimate> seeds;
    if (UseApriltag()) {
      if (!apriltag) {
        apriltag = std::make_unique<internal::ApriltagDetector>(
            options.border_bits, static_cast<float>(options.apriltag_decimate),
            options.max_seed_hamming);
      }
      for (const auto& d : apriltag->Detect(gray.data, gray.cols, gray.rows,
                                            static_cast<int>(gray.step))) {
        TagEstimate t;
        t.tag_id = d.id;
        for (int k = 0; k < 4; ++k) t.corners[k] = Eigen::Vector2d(d.corners[k][0], d.corners[k][1]);
        seeds.push_back(t);
      }
      return seeds;
    }
    internal::QuadOptions qo;
    qo.min_side_px = options.min_tag_size_px;
    qo.min_contrast = static_cast<int>(std::max(options.min_contrast, 10.0));
    for (const Quad& q : internal::FindQuadCandidates(gray, qo)) {
      const internal::TagDecodeResult d = internal::DecodeTag(
          gray, q, options.border_bits, options.max_seed_hamming, options.min_contrast);
      if (!d.ok) continue;
      TagEstimate t;
      t.tag_id = d.code_index;
      for (int k = 0; k < 4; ++k) t.corners[k] = q[(k + d.rotation) % 4];
      seeds.push_back(t);
    }
    return seeds;
  }

  CornerRefinementOptions RefineOptions(double side) const {
    CornerRefinementOptions ro;
    ro.model = options.border_bits == 2 ? CornerModel::kXJunction : CornerModel::kLCorner;
    ro.radius_px = 7.0;
    ro.window_extent = options.refine_radius_rel > 0 ? options.refine_radius_rel
                                                     : (options.border_bits == 2 ? 0.18 : 0.11);
    (void)side;
    ro.min_contrast = options.min_contrast;
    return ro;
  }

  // Refines every corner of `t` not refined yet; returns the number refined.
  int Refine(const cv::Mat& gray, TagEstimate* t) const {
    const double side = t->MinSide();
    const CornerRefinementOptions ro = RefineOptions(side);
    int n = 0;
    for (int k = 0; k < 4; ++k) {
      if (t->refined[k]) {
        ++n;
        continue;
      }
      const Eigen::Vector2d e1 = t->corners[(k + 1) % 4] - t->corners[k];
      const Eigen::Vector2d e2 = t->corners[(k + 3) % 4] - t->corners[k];
      const CornerRefinementResult r = RefineCorner(gray, t->corners[k], e1, e2, ro);
      if (!r.ok) continue;
      t->corners[k] = r.pixel;
      t->refined[k] = true;
      t->sigma[k] = r.sigma_px;
      ++n;
    }
    return n;
  }

  // Step 4 on the 1-bit grid: the tag's four sides fitted as edges, the
  // corners where they meet (corner_refinement.h, RefineQuadByEdges). Corners
  // whose sides fail keep their L-corner fit.
  void RefineByEdges(const cv::Mat& gray, TagEstimate* t) const {
    QuadEdgeRefinementOptions eo;
    eo.border_fraction = 1.0 / 8.0;
    eo.min_contrast = options.min_contrast;
    const QuadEdgeRefinementResult r = RefineQuadByEdges(gray, t->corners, eo);
    for (int k = 0; k < 4; ++k) {
      if (!r.ok[k]) continue;
      t->corners[k] = r.corners[k];
      t->sigma[k] = r.sigma_px[k];
      t->refined[k] = true;
      t->dropped[k] = false;
    }
  }

  // Step 2: keep the seeds that agree with each other. Two seeds at most two
  // tags apart agree when one homography fits both tags' corners (their
  // joint fit's largest residual below 0.5 px + 0.12 of the tag side when
  // both are refined, 1.5 px + 0.12 side otherwise): a local test, so lens
  // distortion matters little (measured on renders, on the ground truth:
  // <= 0.07 side for neighbours at a fisheye's periphery, <= 0.12 side two
  // tags apart, while a tag claiming a neighbouring tag's id leaves >= 0.22
  // side, or 0.15 two apart). The largest group of agreeing seeds is kept,
  // with isolated seeds that no other seed contradicts. One per id.
  std::map<int, TagEstimate> ConsistentSeeds(const Board& board, const std::vector<TagEstimate>& seeds,
                                             std::vector<TagEstimate>* rejected,
                                             DetectionResult* result) const {
    std::map<int, TagEstimate> accepted;
    const int n = static_cast<int>(seeds.size());
    if (n == 0) return accepted;
    std::vector<std::vector<int>> agree(n);
    std::vector<int> near_count(n, 0);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const int dr = std::abs(board.TagRow(seeds[i].tag_id) - board.TagRow(seeds[j].tag_id));
        const int dc = std::abs(board.TagCol(seeds[i].tag_id) - board.TagCol(seeds[j].tag_id));
        if (std::max(dr, dc) > 2 || seeds[i].tag_id == seeds[j].tag_id) continue;
        ++near_count[i];
        ++near_count[j];
        bool refined = true;
        for (int k = 0; k < 4; ++k) refined = refined && seeds[i].refined[k] && seeds[j].refined[k];
        const double tol = (refined ? 0.5 : 1.5) + 0.12 * std::max(seeds[i].MeanSide(), seeds[j].MeanSide());
        if (JointFitError(board, seeds[i], seeds[j]) < tol) {
          agree[i].push_back(j);
          agree[j].push_back(i);
        }
      }
    }
    // Connected components of the agreement graph.
    std::vector<int> component(n, -1);
    std::vector<int> size;
    for (int i = 0; i < n; ++i) {
      if (component[i] >= 0) continue;
      const int c = static_cast<int>(size.size());
      size.push_back(0);
      std::vector<int> stack = {i};
      component[i] = c;
      while (!stack.empty()) {
        const int k = stack.back();
        stack.pop_back();
        ++size[c];
        for (int j : agree[k]) {
          if (component[j] < 0) {
            component[j] = c;
            stack.push_back(j);
          }
        }
      }
    }
    const int largest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
    for (int i = 0; i < n; ++i) {
      const TagEstimate& t = seeds[i];
      const bool keep = component[i] == largest || (size[component[i]] == 1 && near_count[i] == 0);
      if (!keep) {
        // Reported only if grid prediction does not find the tag again.
        rejected->push_back(t);
        continue;
      }
      auto it = accepted.find(t.tag_id);
      if (it == accepted.end()) {
        accepted[t.tag_id] = t;
      } else if ((it->second.corners[0] - t.corners[0]).norm() > 0.2 * t.MeanSide()) {
        // Two places claim the id and both fit: trust neither.
        ++result->num_tags_rejected;
        result->warnings.push_back("tag " + std::to_string(t.tag_id) + " seen twice; both rejected");
        it->second.tag_id = -1;
      }
    }
    for (auto it = accepted.begin(); it != accepted.end();) {
      it = it->second.tag_id < 0 ? accepted.erase(it) : std::next(it);
    }
    return accepted;
  }

  // Accepted tags nearest to (row, col) in the grid, excluding `exclude`:
  // those one tag away when there are at least two, else those two away.
  // With max_distance = 1 only those one tag away.
  std::vector<const TagEstimate*> Neighbours(const Board& board, const std::map<int, TagEstimate>& tags,
                                             int row, int col, int exclude, int max_distance = 2) const {
    std::vector<const TagEstimate*> near1, near2;
    for (const auto& [nid, t] : tags) {
      if (nid == exclude) continue;
      const int d = std::max(std::abs(board.TagRow(nid) - row), std::abs(board.TagCol(nid) - col));
      if (d <= 1) near1.push_back(&t);
      if (d <= 2) near2.push_back(&t);
    }
    return near1.size() >= 2 || max_distance < 2 ? near1 : near2;
  }

  // Step 3: predict and verify the tags not found as seeds.
  void GrowGrid(const cv::Mat& gray, const Board& board, std::map<int, TagEstimate>* tags,
                DetectionResult* result) const {
    const AprilGridParams& p = board.aprilgrid();
    std::map<int, int> tried_with;  // tag id -> number of neighbours at the last try
    for (int sweep = 0; sweep < 4; ++sweep) {
      bool added = false;
      for (int row = 0; row < p.tag_rows; ++row) {
        for (int col = 0; col < p.tag_cols; ++col) {
          const int id = p.tag_id_offset + row * p.tag_cols + col;
          if (tags->count(id)) continue;
          const std::vector<const TagEstimate*> near = Neighbours(board, *tags, row, col, -1);
          if (near.empty()) continue;
          auto tried = tried_with.find(id);
          if (tried != tried_with.end() && tried->second >= static_cast<int>(near.size())) continue;
          tried_with[id] = static_cast<int>(near.size());
          Homography h;
          if (!FitTags(board, near, &h)) continue;
          TagEstimate t;
          t.tag_id = id;
          t.predicted = true;
          const auto ids = board.TagCornerIds(id);
          bool inside = true;
          for (int k = 0; k < 4; ++k) {
            t.corners[k] = internal::Apply(h, BoardXY(board, ids[k]));
            inside = inside && t.corners[k].x() >= 0 && t.corners[k].y() >= 0 &&
                     t.corners[k].x() <= gray.cols - 1 && t.corners[k].y() <= gray.rows - 1;
          }
          if (!inside || !(t.MinSide() >= options.min_tag_size_px)) continue;
          if (internal::SignedArea(t.corners) >= 0) continue;  // seen from behind: bad prediction
          if (options.refine_corners && Refine(gray, &t) < 2) continue;
          const internal::TagDecodeResult d =
              internal::DecodeTag(gray, t.corners, options.border_bits,
                                  options.max_predicted_hamming, options.min_contrast, id);
          if (!d.ok) continue;
          (*tags)[id] = t;
          ++result->num_tags_predicted;
          added = true;
        }
      }
      if (!added) break;
    }
  }

  // Where corner k of tag `id` should be, from the tag's other corners and
  // those of the tags one away (not dropped), weighted towards the corner
  // (see RejectOutliers); false with fewer than two neighbouring tags or 8
  // points. `wrms`: the fit's weighted RMS residual, pixels.
  bool LocalPrediction(const Board& board, const std::map<int, TagEstimate>& tags, int id, int k,
                       Eigen::Vector2d* predicted, double* wrms) const {
    const std::vector<const TagEstimate*> near =
        Neighbours(board, tags, board.TagRow(id), board.TagCol(id), id, /*max_distance=*/1);
    if (near.size() < 2) return false;
    const double size = board.aprilgrid().tag_size;
    const double soft2 = 0.09 * size * size;
    const Eigen::Vector2d p = BoardXY(board, board.TagCornerIds(id)[k]);
    thread_local std::vector<Eigen::Vector2d> from, to;
    thread_local std::vector<double> weight;
    from.clear();
    to.clear();
    weight.clear();
    auto add = [&](const TagEstimate& u, int skip) {
      const auto uids = board.TagCornerIds(u.tag_id);
      for (int j = 0; j < 4; ++j) {
        if (j == skip || u.dropped[j]) continue;
        from.push_back(BoardXY(board, uids[j]));
        to.push_back(u.corners[j]);
        weight.push_back(1.0 / ((from.back() - p).squaredNorm() + soft2));
      }
    };
    add(tags.at(id), k);
    for (const TagEstimate* u : near) add(*u, -1);
    Homography h;
    if (from.size() < 8 ||
        !internal::FitHomography(from.data(), to.data(), weight.data(), static_cast<int>(from.size()), &h))
      return false;
    double sw = 0.0, swr = 0.0;
    for (size_t i = 0; i < from.size(); ++i) {
      sw += weight[i];
      swr += weight[i] * (internal::Apply(h, from[i]) - to[i]).squaredNorm();
    }
    *predicted = internal::Apply(h, p);
    *wrms = std::sqrt(swr / sw);
    return predicted->allFinite();
  }

  // Step 4a: a second try for corners whose fit failed (e.g. from a seed's
  // poor quad corner): from where their surroundings put them.
  void RescueCorners(const cv::Mat& gray, const Board& board, std::map<int, TagEstimate>* tags) const {
    for (auto& [id, t] : *tags) {
      bool retry = false;
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector2d p;
        double wrms;
        if (t.refined[k] || !LocalPrediction(board, *tags, id, k, &p, &wrms)) continue;
        t.corners[k] = p;
        retry = true;
      }
      if (!retry) continue;
      Refine(gray, &t);
      for (int k = 0; k < 4; ++k) t.dropped[k] = !t.refined[k];
    }
  }

  // Step 4b: drop corners that disagree with their surroundings. Each corner
  // is predicted, leaving it out, by a homography fitted to the other corners
  // of its tag and of the tags around it (grid distance 1), weighted by
  // 1 / (d^2 + (0.3 tag size)^2) with d the board distance to the corner: a
  // local fit, so that lens distortion moves the prediction little (on the
  // ground truth of renders: <= 0.06 of the tag side at a fisheye's
  // periphery, where the neighbours' homography alone is off by up to 0.1).
  // The tolerance is the larger of the options' and 6 times the fit's
  // weighted RMS residual (which grows where the neighbourhood is visibly no
  // homography image; <= 5.2 times on that truth). Only tags with at least
  // two neighbouring tags are checked.
  void RejectOutliers(const Board& board, std::map<int, TagEstimate>* tags) const {
    std::map<int, std::array<bool, 4>> drop;
    for (const auto& [id, t] : *tags) {
      std::array<bool, 4> d{{false, false, false, false}};
      const double tol0 = std::max(options.homography_tolerance_px,
                                   options.homography_tolerance_rel * t.MeanSide());
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector2d p;
        double wrms;
        if (t.dropped[k] || !LocalPrediction(board, *tags, id, k, &p, &wrms)) continue;
        d[k] = (p - t.corners[k]).norm() > std::max(tol0, 6.0 * wrms);
      }
      drop[id] = d;
    }
    for (auto& [id, t] : *tags) {
      for (int k = 0; k < 4; ++k) t.dropped[k] = t.dropped[k] || drop[id][k];
    }
  }

  DetectionResult Detect(const cv::Mat& gray) {
    RIGCAL_CHECK(gray.type() == CV_8UC1) << "AprilGridDetector needs an 8-bit grey image";
    DetectionResult result;
    std::map<int, std::vector<TagEstimate>> seeds_by_board;
    for (TagEstimate& t : FindSeeds(gray)) {
      const int b = targets.FindBoardIndexByTagId(t.tag_id);
      if (b < 0) {
        ++result.num_tags_rejected;
        result.warnings.push_back("tag id " + std::to_string(t.tag_id) + " is on no board; ignored");
        continue;
      }
      seeds_by_board[b].push_back(t);
    }
    for (auto& [b, seeds] : seeds_by_board) {
      const Board& board = targets.board(b);
      std::vector<TagEstimate> rejected;
      if (options.refine_corners) {
        for (TagEstimate& t : seeds) Refine(gray, &t);
      }
      std::map<int, TagEstimate> tags = ConsistentSeeds(board, seeds, &rejected, &result);
      if (options.grid_prediction) GrowGrid(gray, board, &tags, &result);
      if (options.refine_corners) {
        for (auto& [id, t] : tags) {
          for (int k = 0; k < 4; ++k) t.dropped[k] = !t.refined[k];
        }
        RescueCorners(gray, board, &tags);
        if (options.border_bits == 1 && options.edge_refinement) {
          for (auto& [id, t] : tags) RefineByEdges(gray, &t);
        }
      }
      RejectOutliers(board, &tags);
      for (const TagEstimate& t : rejected) {
        if (tags.count(t.tag_id)) continue;  // found again where the grid puts it
        ++result.num_tags_rejected;
        std::ostringstream s;
        s << "tag " << t.tag_id << " near (" << std::lround(t.corners[0].x()) << ", "
          << std::lround(t.corners[0].y()) << ") does not fit board " << board.id()
          << "'s grid; rejected";
        result.warnings.push_back(s.str());
      }
      BoardObservation obs;
      obs.board_id = board.id();
      for (const auto& [id, t] : tags) {
        const auto ids = board.TagCornerIds(id);
        for (int k = 0; k < 4; ++k) {
          if (t.dropped[k]) continue;
          CornerObservation c;
          c.corner_id = ids[k];
          c.pixel = t.corners[k];
          c.point_in_board = board.CornerPoint(ids[k]);
          c.sigma_px = options.refine_corners ? std::max(t.sigma[k], options.min_sigma_px) : 0.5;
          obs.corners.push_back(c);
        }
      }
      result.num_tags += static_cast<int>(tags.size());
      if (!obs.corners.empty()) result.boards.push_back(std::move(obs));
    }
    std::sort(result.boards.begin(), result.boards.end(),
              [](const BoardObservation& a, const BoardObservation& b) { return a.board_id < b.board_id; });
    result.status = result.boards.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
    return result;
  }
};

struct AprilGridDetector::Impl {
  AprilGridDetectorOptions options;
  std::vector<GridPipeline> pipelines;  // one per tag border width in use

  DetectionResult Detect(const cv::Mat& gray) {
    DetectionResult result;
    for (GridPipeline& p : pipelines) {
      DetectionResult r = p.Detect(gray);
      for (auto& b : r.boards) result.boards.push_back(std::move(b));
      for (auto& w : r.warnings) result.warnings.push_back(std::move(w));
      result.num_tags += r.num_tags;
      result.num_tags_rejected += r.num_tags_rejected;
      result.num_tags_predicted += r.num_tags_predicted;
    }
    if (pipelines.size() > 1) {
      // A tag of another pipeline's board is "on no board" for this one.
      std::vector<std::string> kept;
      for (auto& w : result.warnings)
        if (w.find("is on no board") == std::string::npos) kept.push_back(std::move(w));
      result.warnings = std::move(kept);
    }
    std::sort(result.boards.begin(), result.boards.end(),
              [](const BoardObservation& a, const BoardObservation& b) { return a.board_id < b.board_id; });
    result.status = result.boards.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
    return result;
  }
};

AprilGridDetector::AprilGridDetector(const TargetSet& targets,
                                     const AprilGridDetectorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.Check();
  impl_->options = options;
  std::map<int, std::vector<Board>> by_border;
  for (const Board& b : targets.boards()) {
    if (!b.IsAprilGrid()) continue;
    by_border[options.border_bits > 0 ? options.border_bits : b.aprilgrid().tag_border_bits].push_back(b);
  }
  RIGCAL_CHECK(!by_border.empty()) << "AprilGridDetector needs at least one AprilGrid";
  for (auto& [bits, boards] : by_border) {
    GridPipeline p;
    p.targets = TargetSet(std::move(boards));
    p.options = options;
    p.options.border_bits = bits;
    impl_->pipelines.push_back(std::move(p));
  }
}

AprilGridDetector::~AprilGridDetector() = default;
AprilGridDetector::AprilGridDetector(AprilGridDetector&&) noexcept = default;
AprilGridDetector& AprilGridDetector::operator=(AprilGridDetector&&) noexcept = default;

DetectionResult AprilGridDetector::Detect(const cv::Mat& gray) { return impl_->Detect(gray); }

const AprilGridDetectorOptions& AprilGridDetector::options() const { return impl_->options; }

}  // namespace rigcal
