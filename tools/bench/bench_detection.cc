// Benchmark (not a test): rigcal's detectors against OpenCV's aruco
// (DICT_APRILTAG_36h11, markerBorderBits = 2, sub-pixel corner refinement),
// stock apriltag 3 (its tag36h11, and the same with the border widened to
// Kalibr's 2 bits), and raw cv::findChessboardCornersSB / classic +
// cornerSubPix, on the same rendered images at 752x480 and 1280x1024 (Kalibr
// AprilGrid 6x6 and a 9x6 checkerboard, noise sigma 2, blur sigma 0.6), plus
// the real EuRoC AprilGrid images. Every method runs on one thread
// (cv::setNumThreads(1) for OpenCV, whose aruco and checkerboard detectors
// otherwise spread over all cores; apriltag's nthreads = 1; rigcal's
// detectors use one thread per image), one detector object per method;
// timing excludes rendering and image reading. After each set a line gives
// rigcal's time over the fastest peer's. Then boards people own (issue 20): the
// product's renderer draws the ChArUco and asymmetric circle-grid stereo scenes of
// tests/calibration/scenes (640x480, noise 1, blur 0.8; into a temporary folder), and
// rigcal's CharucoDetector and CircleGridDetector run beside OpenCV's detectMarkers +
// interpolateCornersCharuco (as OpenCV 4.6 returns them, and less its +0.5 px shift) and
// cv::findCirclesGrid (its blob centres, ids by rigcal's labelling).
//
//   build/bench_detection [--views N] [--euroc DIR] [--scenes DIR] [--repeats R] [--only TEXT] [--size W]
//
// --repeats R: time each method R times over the set, the repeats
// interleaved across the methods, and report each one's fastest run (the
// machine is shared and noisy). --only TEXT: run only the methods whose
// name contains TEXT. --size W: only the resolution of width W. Under
// `valgrind --tool=callgrind --collect-atstart=no` only the detector calls
// are counted (the renders and the scoring are not), so with --only the
// instruction count per image is the total Ir divided by the images run
// (single-threaded OpenCV matters there too: its worker threads' work is not
// counted by the toggle, which once made aruco look like 26M instead of 54M
// instructions per 752x480 image).
#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define RIGCAL_BENCH_CALLGRIND 1
#endif
#endif
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rigcal/detection/aprilgrid_detector.h"
#include "rigcal/detection/charuco_detector.h"
#include "rigcal/detection/checkerboard_detector.h"
#include "rigcal/detection/circlegrid_detector.h"
#include "rigcal/render/render_dataset.h"
#include "rigcal/util/random.h"
#include "detection_test_util.h"
#include "synthetic_board.h"

namespace {

using rigcal::Board;
using Corners = std::map<int, Eigen::Vector2d>;  // corner id -> pixel
using DetectFn = std::function<Corners(const cv::Mat&)>;

struct Image {
  cv::Mat gray;
  Corners truth;      // corners on the image
  Corners expected;   // corners of fully visible tags / boards
};

struct Stats {
  long expected = 0, found = 0, wrong = 0, matched = 0;
  double sum_sq = 0, seconds = 0;
  int images = 0;
};

int g_repeats = 1;
std::string g_only;

Stats RunOnce(const DetectFn& fn, const std::vector<Image>& images) {
  Stats s;
  for (const Image& im : images) {
    const auto t0 = std::chrono::steady_clock::now();
#ifdef RIGCAL_BENCH_CALLGRIND
    CALLGRIND_TOGGLE_COLLECT;
#endif
    const Corners got = fn(im.gray);
#ifdef RIGCAL_BENCH_CALLGRIND
    CALLGRIND_TOGGLE_COLLECT;
#endif
    s.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++s.images;
    for (const auto& [id, p] : im.expected) {
      ++s.expected;
      s.found += got.count(id);
    }
    for (const auto& [id, p] : got) {
      auto it = im.truth.find(id);
      const double e = it == im.truth.end() ? 1e9 : (p - it->second).norm();
      if (e > 3.0) {
        ++s.wrong;
      } else {
        ++s.matched;
        s.sum_sq += e * e;
      }
    }
  }
  return s;
}

// Per set: rigcal's time and the fastest peer's (ms per image).
struct Race {
  double rigcal_ms = 0.0, peer_ms = 1e18;
  std::string peer;
  void Add(const char* name, const Stats& s) {
    const double ms = 1e3 * s.seconds / std::max(1, s.images);
    if (std::strncmp(name, "rigcal", 6) == 0) {
      rigcal_ms = ms;
    } else if (ms < peer_ms) {
      peer_ms = ms;
      peer = name;
    }
  }
  void Print() const {
    if (rigcal_ms > 0 && !peer.empty())
      std::printf("  -> rigcal / fastest peer (%s): %.2fx\n", peer.c_str(), rigcal_ms / peer_ms);
  }
};
Race g_race;

bool Selected(const char* name);
void Print(const char* name, const Stats& s);

// The selected methods on one set, each timed g_repeats times, the repeats
// interleaved across methods (so that a busy spell of the shared machine
// hits them alike); each method's fastest run is printed (the scores are
// the same in every run), then rigcal's time over the fastest peer's.
void RunSet(const std::vector<std::pair<const char*, DetectFn>>& methods, const std::vector<Image>& images) {
  std::vector<Stats> best(methods.size());
  std::vector<bool> have(methods.size(), false);
  for (int r = 0; r < g_repeats; ++r) {
    for (size_t m = 0; m < methods.size(); ++m) {
      if (!Selected(methods[m].first)) continue;
      const Stats s = RunOnce(methods[m].second, images);
      if (!have[m] || s.seconds < best[m].seconds) best[m] = s;
      have[m] = true;
    }
  }
  g_race = Race();
  for (size_t m = 0; m < methods.size(); ++m)
    if (have[m]) Print(methods[m].first, best[m]);
  g_race.Print();
}

bool Selected(const char* name) { return g_only.empty() || std::strstr(name, g_only.c_str()) != nullptr; }

void Print(const char* name, const Stats& s) {
  g_race.Add(name, s);
  std::printf("  %-44s %7.1f%% %6ld %8.4f %9.1f %8.2f\n", name, 100.0 * s.found / std::max(1L, s.expected),
              s.wrong, s.matched ? std::sqrt(s.sum_sq / s.matched) : 0.0, s.images / s.seconds,
              1e3 * s.seconds / s.images);
}

std::vector<Image> Render(const Board& board, int width, int height, int views, uint64_t seed) {
  std::vector<Image> out;
  rigcal::Random rng(seed);
  const double scale = width / 752.0;
  for (int i = 0; i < views; ++i) {
    rigcal::testing::SyntheticView v;
    v.width = width;
    v.height = height;
    v.focal_px = 460.0 * scale;
    v.blur_sigma_px = 0.6;
    v.noise_sigma = 2.0;
    v.seed = static_cast<unsigned>(seed + i);
    v.supersampling = 4;
    const double d = board.IsAprilGrid() ? rng.Uniform(0.8, 1.8) : rng.Uniform(0.4, 0.8);
    rigcal::testing::LookAtBoard(board, d, rng.Uniform(0, 50), rng.Uniform(0, 360), rng.Uniform(0, 360) + 7, &v);
    const auto img = rigcal::testing::RenderBoard(board, v);
    Image im;
    im.gray = img.gray;
    for (const auto& [id, p] : img.corners)
      if (p.x() >= 0 && p.y() >= 0 && p.x() <= width - 1 && p.y() <= height - 1) im.truth[id] = p;
    if (board.IsAprilGrid()) {
      for (int tag : rigcal::testing::FullyVisibleTags(board, img, 0.0, width, height))
        for (int c : board.TagCornerIds(tag)) im.expected[c] = img.corners.at(c);
    } else if (im.truth.size() == board.corners().size()) {
      im.expected = im.truth;
    }
    out.push_back(std::move(im));
  }
  return out;
}

// apriltag 3 through its C API, as a peer (stock family, or border widened).
class Apriltag3 {
 public:
  explicit Apriltag3(bool widen) {
    family_ = tag36h11_create();
    if (widen) {
      family_->width_at_border += 2;
      family_->total_width += 2;
      for (uint32_t i = 0; i < family_->nbits; ++i) {
        family_->bit_x[i] += 1;
        family_->bit_y[i] += 1;
      }
    }
    td_ = apriltag_detector_create();
    td_->nthreads = 1;
    td_->quad_decimate = 2.0;
    apriltag_detector_add_family(td_, family_);
  }
  ~Apriltag3() {
    apriltag_detector_destroy(td_);
    tag36h11_destroy(family_);
  }
  Corners Detect(const cv::Mat& gray) {
    image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step), gray.data};
    zarray_t* dets = apriltag_detector_detect(td_, &im);
    Corners out;
    for (int i = 0; i < zarray_size(dets); ++i) {
      apriltag_detection_t* d;
      zarray_get(dets, i, &d);
      if (d->id >= 36) continue;
      for (int k = 0; k < 4; ++k) out[4 * d->id + k] = Eigen::Vector2d(d->p[k][0] - 0.5, d->p[k][1] - 0.5);
    }
    apriltag_detections_destroy(dets);
    return out;
  }

 private:
  apriltag_family_t* family_;
  apriltag_detector_t* td_;
};

Corners Aruco(const cv::Mat& gray, const cv::Ptr<cv::aruco::Dictionary>& dict,
              const cv::Ptr<cv::aruco::DetectorParameters>& params) {
  std::vector<std::vector<cv::Point2f>> quads;
  std::vector<int> ids;
  cv::aruco::detectMarkers(gray, dict, quads, ids, params);
  Corners out;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] >= 36) continue;
    // aruco: top-left, top-right, bottom-right, bottom-left of the printed marker.
    // Its DICT_APRILTAG_36h11 codes are stored turned by 180° against
    // apriltag's, so corner j maps to AprilGrid corner k = (5 - j) % 4
    // (found by matching against the renders' truth).
    for (int j = 0; j < 4; ++j) out[4 * ids[i] + (5 - j) % 4] = Eigen::Vector2d(quads[i][j].x, quads[i][j].y);
  }
  return out;
}

Corners ToCorners(const rigcal::DetectionResult& r) {
  Corners out;
  for (const auto& b : r.boards)
    for (const auto& c : b.corners) out[c.corner_id] = c.pixel;
  return out;
}

// Raw OpenCV checkerboard corners, ids by OpenCV's order made canonical by
// the nearest truth ordering (a favour to the peer: its 180° flips are not counted).
Corners OrderLike(const std::vector<cv::Point2f>& pts, int cols, int rows, const Corners& truth) {
  Corners best;
  double best_err = 1e18;
  for (int flip = 0; flip < 4; ++flip) {
    Corners c;
    double err = 0;
    for (int r = 0; r < rows; ++r) {
      for (int k = 0; k < cols; ++k) {
        const int rr = flip & 1 ? rows - 1 - r : r, kk = flip & 2 ? cols - 1 - k : k;
        const int id = rr * cols + kk;
        c[id] = Eigen::Vector2d(pts[r * cols + k].x, pts[r * cols + k].y);
        auto it = truth.find(id);
        if (it != truth.end()) err += (c[id] - it->second).norm();
      }
    }
    if (err < best_err) {
      best_err = err;
      best = c;
    }
  }
  return best;
}

// The images of a scene rendered by the product's renderer, with their truth (every board
// corner on the image counts as expected).
std::vector<Image> RenderScene(const std::string& scene_path, const std::string& out_dir) {
  const rigcal::Scene scene = rigcal::ReadSceneYaml(scene_path);
  rigcal::RenderOptions options;
  options.overwrite = true;
  rigcal::RenderDataset(scene, options, out_dir);
  std::vector<Image> images;
  for (const auto& [key, corners] :
       rigcal::testing::ReadCornerTruth(out_dir + "/groundtruth/corners.csv")) {
    Image im;
    im.gray = cv::imread(out_dir + "/cam" + std::to_string(key.second) + "/" + key.first + ".png",
                         cv::IMREAD_GRAYSCALE);
    im.truth = im.expected = corners;
    if (!im.gray.empty()) images.push_back(std::move(im));
  }
  return images;
}

void RunOwnedBoards(const std::string& scenes_dir) {
  const std::string tmp =
      (std::filesystem::temp_directory_path() / ("rigcal_bench_owned_" + std::to_string(::getpid())))
          .string();
  const std::string charuco_scene = scenes_dir + "/stereo_charuco.yaml";
  const std::string circles_scene = scenes_dir + "/stereo_acircles.yaml";
  if (!std::filesystem::exists(charuco_scene) || !std::filesystem::exists(circles_scene)) {
    std::printf("(scenes for ChArUco / circle grids not found in %s: skipped)\n", scenes_dir.c_str());
    return;
  }
  {
    const auto images = RenderScene(charuco_scene, tmp + "/charuco");
    const rigcal::TargetSet targets = rigcal::ReadSceneYaml(charuco_scene).targets;
    const rigcal::CharucoDetector detector(targets, rigcal::CharucoDetectorOptions());
    std::printf("ChArUco 9x7 DICT_4X4_50, 640x480, %zu rendered images\n", images.size());
    RunSet({{"rigcal CharucoDetector", [&](const cv::Mat& g) { return ToCorners(detector.Detect(g)); }},
            {"OpenCV detectMarkers + interpolateCorners",
             [&](const cv::Mat& g) { return rigcal::testing::OpenCvCharucoCorners(targets.board(0), g, false); }},
            {"  the same less OpenCV 4.6's +0.5 px shift",
             [&](const cv::Mat& g) { return rigcal::testing::OpenCvCharucoCorners(targets.board(0), g, true); }}},
           images);
  }
  {
    const auto images = RenderScene(circles_scene, tmp + "/circles");
    const rigcal::TargetSet targets = rigcal::ReadSceneYaml(circles_scene).targets;
    const rigcal::CircleGridDetector detector(targets, rigcal::CircleGridDetectorOptions());
    rigcal::CircleGridDetectorOptions raw;
    raw.refine_centers = false;
    const rigcal::CircleGridDetector opencv(targets, raw);
    std::printf("Asymmetric circle grid 6x11, 640x480, %zu rendered images\n", images.size());
    RunSet({{"rigcal CircleGridDetector", [&](const cv::Mat& g) { return ToCorners(detector.Detect(g)); }},
            {"cv::findCirclesGrid (blob centres)", [&](const cv::Mat& g) { return ToCorners(opencv.Detect(g)); }}},
           images);
  }
  std::filesystem::remove_all(tmp);
}

}  // namespace

int main(int argc, char** argv) {
  int views = 30;
  int only_width = 0;
  std::string euroc = std::string(RIGCAL_SHARED_DATA_DIR) + "/euroc_cam_april/images";
  std::string scenes = std::string(RIGCAL_SOURCE_DIR) + "/tests/calibration/scenes";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--views")) views = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--euroc")) euroc = argv[i + 1];
    if (!std::strcmp(argv[i], "--scenes")) scenes = argv[i + 1];
    if (!std::strcmp(argv[i], "--repeats")) g_repeats = std::max(1, std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--only")) g_only = argv[i + 1];
    if (!std::strcmp(argv[i], "--size")) only_width = std::atoi(argv[i + 1]);
  }
  cv::setNumThreads(1);  // OpenCV's parallel loops off: every method on one thread
  rigcal::AprilGridParams ap;
  const rigcal::TargetSet grid({rigcal::MakeAprilGrid(ap)});
  rigcal::CheckerboardParams cp;
  cp.cols = 9;
  cp.rows = 6;
  const rigcal::TargetSet checker({rigcal::MakeCheckerboard(cp)});

  rigcal::AprilGridDetector rigcal_grid(grid, rigcal::AprilGridDetectorOptions());
  rigcal::CheckerboardDetector rigcal_checker(checker, rigcal::CheckerboardDetectorOptions());
  Apriltag3 stock(false), widened(true);
  auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  auto params = cv::aruco::DetectorParameters::create();
  params->markerBorderBits = 2;
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;

  std::printf("rigcal detection benchmark: %d rendered views per set (noise 2, blur 0.6), every method on "
              "1 thread (cv::setNumThreads(1)), fastest of %d runs\n", views, g_repeats);
  std::printf("  %-44s %8s %6s %8s %9s %8s\n", "method", "recall", "wrong", "RMS px", "images/s", "ms/img");
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{752, 480}, {1280, 1024}}) {
    if (only_width > 0 && w != only_width) continue;
    const auto images = Render(grid.board(0), w, h, views, 1000 + w);
    std::printf("Kalibr AprilGrid 6x6, %dx%d (recall over corners of fully visible tags)\n", w, h);
    RunSet({{"rigcal AprilGridDetector", [&](const cv::Mat& g) { return ToCorners(rigcal_grid.Detect(g)); }},
            {"OpenCV aruco (36h11, borderBits 2, subpix)", [&](const cv::Mat& g) { return Aruco(g, dict, params); }},
            {"apriltag 3, stock tag36h11", [&](const cv::Mat& g) { return stock.Detect(g); }},
            {"apriltag 3, tag36h11 border widened to 2", [&](const cv::Mat& g) { return widened.Detect(g); }}},
           images);
    if (!g_only.empty() && !Selected("rigcal CheckerboardDetector") && !Selected("raw findChessboardCornersSB") &&
        !Selected("findChessboardCorners + cornerSubPix"))
      continue;
    const auto boards = Render(checker.board(0), w, h, views, 2000 + w);
    std::printf("Checkerboard 9x6, %dx%d\n", w, h);
    std::map<const cv::Mat*, const Image*> truth_of;
    for (const auto& im : boards) truth_of[&im.gray] = &im;
    RunSet({{"rigcal CheckerboardDetector", [&](const cv::Mat& g) { return ToCorners(rigcal_checker.Detect(g)); }},
            {"raw findChessboardCornersSB",
             [&](const cv::Mat& g) {
               std::vector<cv::Point2f> pts;
               if (!cv::findChessboardCornersSB(g, cv::Size(9, 6), pts)) return Corners();
               return OrderLike(pts, 9, 6, truth_of.at(&g)->truth);
             }},
            {"findChessboardCorners + cornerSubPix",
             [&](const cv::Mat& g) {
               std::vector<cv::Point2f> pts;
               if (!cv::findChessboardCorners(g, cv::Size(9, 6), pts,
                                              cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
                 return Corners();
               cv::cornerSubPix(g, pts, cv::Size(5, 5), cv::Size(-1, -1),
                                cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
               return OrderLike(pts, 9, 6, truth_of.at(&g)->truth);
             }}},
           boards);
  }
  if (g_only.empty() || Selected("CharucoDetector") || Selected("CircleGridDetector")) {
    RunOwnedBoards(scenes);
  }
  if (g_only.empty() && std::filesystem::is_directory(euroc)) {
    std::printf("Real EuRoC images (%s): tags found of 36 fully visible, per image\n", euroc.c_str());
    for (const auto& e : std::filesystem::directory_iterator(euroc)) {
      const cv::Mat g = cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE);
      auto tags = [](const Corners& c) { return static_cast<int>(c.size() / 4); };
      std::printf("  %-36s rigcal %2d  aruco %2d  apriltag3 %2d  apriltag3-widened %2d\n",
                  e.path().filename().string().c_str(), tags(ToCorners(rigcal_grid.Detect(g))),
                  tags(Aruco(g, dict, params)), tags(stock.Detect(g)), tags(widened.Detect(g)));
    }
  }
  return 0;
}
