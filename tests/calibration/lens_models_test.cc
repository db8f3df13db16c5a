// Camera models beyond radtan-4 (issue 19), through `rigcal calibrate` on renders of
// tests/calibration/scenes/lens_models.yaml (pinhole-radtan5, pinhole-rational,
// omni-radtan, omni-none side by side) and fisheye_stereo.yaml (a 200-degree
// double-sphere and extended-unified pair):
//  - every model calibrates back to its truth: focal length within 0.05%, principal
//    point within 0.1 px, the model's other parameters within 3 of their sigmas;
//  - `--models auto` picks the rational model for the strongly distorted lens and
//    reports radtan-4 rejected with its held-out RMS;
//  - the 200-degree pair: every tag within 35 degrees of the axis and 90% of those at
//    35-70 degrees detected (fewer beyond: see the test), both cameras at the noise floor, the stereo
//    transform within 3 sigma of the truth.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "calibrate_test_util.h"
#include "detection_test_util.h"
#include "rigcal/detection/aprilgrid_detector.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/util/atomic_file.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using namespace calibrate_test;

// results.json's calibrated camera `k` against the set's true camera `k`; prints the
// errors. `focal_sigmas` > 0: the focal length may instead be within that many sigmas
// (omni-radtan: its xi, focal length and k1 are nearly interchangeable, and the sigma
// says how far apart they may be).
void ExpectCameraMatchesTruth(const Json& camera, const Camera& truth, double focal_sigmas = 0.0) {
  const std::vector<double> params = camera["params"].get<std::vector<double>>();
  const std::vector<double> sigma = camera["params_sigma"].get<std::vector<double>>();
  const std::string name = camera["name"].get<std::string>() + " " +
                           camera["camera_model"].get<std::string>();
  ASSERT_EQ(camera["camera_model"], CameraModelName(truth.model_id));
  ASSERT_EQ(params.size(), truth.params.size()) << name;
  ASSERT_EQ(sigma.size(), truth.params.size()) << name;
  double worst_focal = 0.0, worst_pp = 0.0, worst_sigmas = 0.0;
  for (int i = 0; i < 2; ++i) {
    const double rel = std::abs(params[i] / truth.params[i] - 1.0);
    worst_focal = std::max(worst_focal, rel);
    const double z = std::abs(params[i] - truth.params[i]) / sigma[i];
    if (focal_sigmas > 0.0) {
      EXPECT_LE(z, focal_sigmas) << name << " focal " << i;
    } else {
      EXPECT_LE(rel, 5e-4) << name << " focal " << i;
    }
  }
  for (int i = 2; i < 4; ++i) {
    worst_pp = std::max(worst_pp, std::abs(params[i] - truth.params[i]));
    EXPECT_LE(std::abs(params[i] - truth.params[i]), 0.1) << name << " principal point " << i;
  }
  for (size_t i = 4; i < params.size(); ++i) {
    const double z = std::abs(params[i] - truth.params[i]) / sigma[i];
    worst_sigmas = std::max(worst_sigmas, z);
    EXPECT_LE(z, 3.0) << name << " parameter " << i << ": " << params[i] << " vs "
                      << truth.params[i] << " +- " << sigma[i];
  }
  std::printf("[ measured ] %s: focal %.4f%% off, principal point %.4f px off, other "
              "parameters within %.2f sigma, RMS %.4f px\n",
              name.c_str(), 100.0 * worst_focal, worst_pp, worst_sigmas,
              camera["reprojection_rms_px"].get<double>());
  EXPECT_LT(camera["reprojection_rms_px"].get<double>(), 0.03) << name;  // the noise floor
}

std::vector<Camera> TrueCameras(const std::string& set) {
  const Camchain chain = ReadCamchainYaml(Rendered(set) + "/groundtruth/camchain.yaml");
  std::vector<Camera> cameras;
  for (const CamchainCamera& c : chain.cameras) cameras.push_back(ToCamera(c.intrinsics));
  return cameras;
}

TEST(LensModels, EveryModelCalibratesBackToItsTruth) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "detecting 160 images and calibrating 4 cameras take minutes under ASan; the "
                  "fisheye pair below runs the wide-angle models' paths sanitized";
#endif
  const std::string out = testing::MakeTempDir("lens_models");
  const Outcome r = Calibrate({Rendered("lens_models"), "--models", "pinhole-radtan5",
                               "pinhole-rational", "omni-radtan", "omni-none", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  const std::vector<Camera> truth = TrueCameras("lens_models");
  ASSERT_EQ(j["cameras"].size(), truth.size());
  for (size_t k = 0; k < truth.size(); ++k) {
    EXPECT_EQ(j["cameras"][k]["intrinsics_status"], "ok") << k;
    ExpectCameraMatchesTruth(j["cameras"][k], truth[k],
                             truth[k].model_id == CameraModelId::kOmniRadtan ? 3.0 : 0.0);
    // The right model leaves no radial structure to warn of.
    EXPECT_FALSE(j["cameras"][k].contains("radial_structure")) << j["cameras"][k]["radial_structure"];
  }
  // camchain.yaml carries each model; the OpenCV ones in the extension.
  const Camchain written = ReadCamchainYaml(out + "/camchain.yaml");
  for (size_t k = 0; k < truth.size(); ++k) {
    EXPECT_EQ(ToCamera(written.cameras[k].intrinsics).model_id, truth[k].model_id) << k;
  }
  EXPECT_EQ(written.cameras[1].intrinsics.opencv_distortion_coeffs.size(), 8u);
  // Stereo files: the pinhole pair only (cv::stereoRectify has no omni model).
  EXPECT_TRUE(fs::exists(out + "/stereo_cam0_cam1.yaml"));
  EXPECT_FALSE(fs::exists(out + "/stereo_cam0_cam2.yaml"));
}

// The strongly distorted lens alone (cam1 of the render as a one-camera dataset):
// --models auto chooses the rational model (or a richer one) and reports pinhole-radtan
// rejected by the held-out RMS.
TEST(LensModels, AutoPicksTheRationalModelForAStronglyDistortedLens) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "30 calibrations take minutes under ASan; pose/model_selection_test runs the "
                  "selection sanitized on a smaller problem";
#endif
  const std::string dir = testing::MakeTempDir("lens_auto");
  fs::create_directories(dir + "/data");
  fs::create_directory_symlink(Rendered("lens_models") + "/cam1", dir + "/data/cam0");
  fs::copy_file(Rendered("lens_models") + "/target.yaml", dir + "/data/target.yaml");
  const Outcome r = Calibrate({dir + "/data", "--models", "auto", "--out", dir + "/out"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(dir + "/out/results.json");
  const Json& camera = j["cameras"][0];
  ASSERT_TRUE(camera.contains("model_selection"));
  const Json& selection = camera["model_selection"];
  EXPECT_TRUE(selection["cross_validated"].get<bool>());
  EXPECT_EQ(selection["chosen"], "pinhole-rational") << selection.dump(2);
  double radtan = -1.0, chosen = -1.0;
  for (const Json& c : selection["candidates"]) {
    std::printf("[ measured ] %-17s %2d params: train %.4f px, held-out %.4f px: %s\n",
                c["camera_model"].get<std::string>().c_str(), c["num_params"].get<int>(),
                c["rms_px"].is_null() ? -1.0 : c["rms_px"].get<double>(),
                c["heldout_rms_px"].is_null() ? -1.0 : c["heldout_rms_px"].get<double>(),
                c["verdict"].get<std::string>().c_str());
    if (c["camera_model"] == "pinhole-radtan") {
      radtan = c["heldout_rms_px"].get<double>();
      EXPECT_EQ(c["verdict"].get<std::string>().rfind("rejected: held-out RMS", 0), 0u)
          << c["verdict"];
    }
    if (c["verdict"] == "chosen") chosen = c["heldout_rms_px"].get<double>();
  }
  EXPECT_GT(radtan, 10.0 * chosen);
  ExpectCameraMatchesTruth(camera, TrueCameras("lens_models")[1]);
  // The console names the choice and the candidates; report.html has the table and the
  // two plots that show an under-fitted lens.
  EXPECT_NE(r.out.find("model chosen by --models auto: pinhole-rational"), std::string::npos)
      << r.out;
  const std::string html = ReadFileToString(dir + "/out/report.html");
  EXPECT_NE(html.find("<th>held-out RMS (px)</th>"), std::string::npos);
  EXPECT_NE(html.find("alt=\"Radial residual vs radius cam0\""), std::string::npos);
  EXPECT_NE(html.find("alt=\"Mean residual per cell cam0\""), std::string::npos);
}

// The same lens under radtan-4: calibrated (RMS far above the noise floor), with the
// warning that names the radial structure left in the residuals.
TEST(LensModels, UnderFittedLensWarnsOfRadialStructure) {
  const std::string dir = testing::MakeTempDir("lens_underfit");
  fs::create_directories(dir + "/data");
  fs::create_directory_symlink(Rendered("lens_models") + "/cam1", dir + "/data/cam0");
  fs::copy_file(Rendered("lens_models") + "/target.yaml", dir + "/data/target.yaml");
  const Outcome r = Calibrate({dir + "/data", "--out", dir + "/out"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("cam0: the residuals still show radial structure"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("richer model than pinhole-radtan"), std::string::npos) << r.err;
  const Json j = ReadJson(dir + "/out/results.json");
  EXPECT_TRUE(j["cameras"][0].contains("radial_structure"));
  EXPECT_GT(j["cameras"][0]["reprojection_rms_px"].get<double>(), 0.2);
}

TEST(LensModels, TwoHundredDegreeFisheyePair) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "detecting 80 fisheye images and three starts per camera take minutes under "
                  "ASan; camera/wide_models_test and pose/model_selection_test run the models "
                  "and the wide-angle calibration sanitized";
#endif
  const std::string set = Rendered("fisheye_stereo");
  // Detection: the corners of every fully visible tag, by the angle of the tag's centre
  // off the optical axis (from the true camera). Measured: 100% below 35 degrees, 94% at
  // 35-70 and 18% beyond 70, where a tag's sides bend visibly and the detector, which
  // fits straight sides, misses most (issue 19 leaves this open).
  const TargetSet targets = ReadTargetYaml(set + "/target.yaml");
  const testing::CornerTruth truth = testing::ReadCornerTruth(set + "/groundtruth/corners.csv");
  const std::vector<Camera> cameras = TrueCameras("fisheye_stereo");
  AprilGridDetector detector(targets, AprilGridDetectorOptions());
  testing::MatchStats stats;
  const double ring_edges[] = {35.0, 70.0, 180.0};
  int found[3] = {0, 0, 0}, expected[3] = {0, 0, 0};
  for (int cam = 0; cam < 2; ++cam) {
    for (const auto& e : fs::directory_iterator(set + "/cam" + std::to_string(cam))) {
      const cv::Mat gray = cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(gray.empty()) << e.path();
      const auto it = truth.find({e.path().stem().string(), cam});
      const std::map<int, Eigen::Vector2d> none;
      const std::map<int, Eigen::Vector2d>& corners = it == truth.end() ? none : it->second;
      const DetectionResult result = detector.Detect(gray);
      stats.Add(testing::Match(targets, corners, result));
      std::set<int> detected;
      for (const BoardObservation& b : result.boards) {
        for (const CornerObservation& c : b.corners) detected.insert(c.corner_id);
      }
      for (const auto& [id, pixel] : corners) {
        if (id % 4 != 0) continue;  // a tag's corners are 4 t .. 4 t + 3
        Eigen::Vector2d centre = Eigen::Vector2d::Zero();
        bool whole = true, all_found = true;
        for (int k = 0; k < 4; ++k) {
          const auto c = corners.find(id + k);
          whole = whole && c != corners.end();
          if (c != corners.end()) centre += c->second / 4.0;
          all_found = all_found && detected.count(id + k);
        }
        Eigen::Vector3d ray;
        if (!whole || !cameras[cam].Unproject(centre, &ray)) continue;
        const double angle = std::acos(std::min(1.0, ray.z())) * 180.0 / 3.14159265358979;
        const int ring = angle < ring_edges[0] ? 0 : angle < ring_edges[1] ? 1 : 2;
        ++expected[ring];
        found[ring] += all_found;
      }
    }
  }
  std::printf("[ measured ] 200-degree fisheye pair, detection: %s\n", stats.ToString().c_str());
  for (int ring = 0; ring < 3; ++ring) {
    std::printf("[ measured ]   tags %3.0f-%3.0f deg off axis: %d of %d found (%.1f%%)\n",
                ring == 0 ? 0.0 : ring_edges[ring - 1], ring_edges[ring], found[ring],
                expected[ring], 100.0 * found[ring] / std::max(1, expected[ring]));
  }
  EXPECT_EQ(stats.wrong, 0);
  EXPECT_GE(found[0], 0.99 * expected[0]);
  EXPECT_GE(found[1], 0.90 * expected[1]);
  EXPECT_GT(expected[2], 100);  // the sweep does carry tags past 70 degrees
  EXPECT_GE(stats.Recall(), 0.80);
  // Calibration: both models back to their truth, the pair within 3 sigma.
  const std::string out = testing::MakeTempDir("fisheye_stereo");
  const Outcome r = Calibrate({set, "--models", "ds-none", "eucm-none", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  for (size_t k = 0; k < 2; ++k) ExpectCameraMatchesTruth(j["cameras"][k], cameras[k]);
  const Json& A = j["pairs"][0]["models"]["A"];
  ASSERT_EQ(A["status"], "ok");
  const ModelError e = ErrorOf(A, GroundTruth("fisheye_stereo"));
  std::printf("[ measured ] 200-degree fisheye pair, Model A: %.4f mm, %.5f deg off, max %.2f sigma\n",
              e.trans_mm, e.rot_deg, e.max_sigmas);
  EXPECT_LE(e.max_sigmas, 3.0);
  EXPECT_LE(e.trans_mm, 0.05);
  EXPECT_LE(e.rot_deg, 0.005);
  // No OpenCV stereo file for these models, and the warning says why.
  EXPECT_FALSE(fs::exists(out + "/stereo_cam0_cam1.yaml"));
  EXPECT_NE(r.err.find("stereo_cam0_cam1.yaml not written"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rigcal
