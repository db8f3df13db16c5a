// camchain.yaml with every camera model: Kalibr's layouts for omni, ds and
// eucm (model parameters before fu, fv, pu, pv), distortion_model none, the
// opencv_distortion_coeffs extension of the OpenCV 5- and 8-coefficient
// models, write -> read round trips, and the errors of malformed entries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "camera/test_cameras.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

// Kalibr's wiki example of a camchain ("YAML formats"): a pinhole camera and
// an omni camera with radtan distortion, with Kalibr's IMU keys.
const char* kKalibrWikiOmniChain = R"(cam0:
  camera_model: pinhole
  intrinsics: [461.629, 460.152, 362.680, 246.049]
  distortion_model: radtan
  distortion_coeffs: [-0.27695497, 0.06712482, 0.00087538, 0.00011556]
  T_cam_imu:
  - [0.01779318, 0.99967549,-0.01822936, 0.07008565]
  - [-0.9998017, 0.01795239, 0.00860714,-0.01771023]
  - [0.00893160, 0.01807260, 0.99979678, 0.00399246]
  - [0.0, 0.0, 0.0, 1.0]
  timeshift_cam_imu: -8.121e-05
  rostopic: /cam0/image_raw
  resolution: [752, 480]
cam1:
  camera_model: omni
  intrinsics: [0.80065662, 833.006, 830.345, 373.850, 253.749]
  distortion_model: radtan
  distortion_coeffs: [-0.33518750, 0.13211436, 0.00055967, 0.00057686]
  T_cn_cnm1:
  - [ 0.99998854, 0.00216014, 0.00427195,-0.11003785]
  - [-0.00221074, 0.99992702, 0.01187697, 0.00045792]
  - [-0.00424598,-0.01188627, 0.99992034,-0.00064487]
  - [0.0, 0.0, 0.0, 1.0]
  rostopic: /cam1/image_raw
  resolution: [752, 480]
)";

// A double-sphere stereo camchain in the form kalibr_calibrate_cameras
// --models ds-none ds-none writes (keys sorted, distortion_coeffs [], a long
// list wrapped onto a second line). cam0 and the first two rows of T_cn_cnm1
// are from a published Kalibr calibration of a 1440x1080 fisheye pair; cam1's
// intrinsics are made up and the third row completes the rotation.
const char* kKalibrDsChain = R"(cam0:
  cam_overlaps: [1]
  camera_model: ds
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [-0.19963086018860057, 0.5924590037637837, 317.552559595926, 316.1745713358917,
    724.8551471226007, 546.5708052642561]
  resolution: [1440, 1080]
  rostopic: /fisheye_left/image_raw
cam1:
  T_cn_cnm1:
  - [0.9994397899015358, 0.01583231520610129, 0.029486338477008038, -0.1982100882850154]
  - [-0.014069141538300084, 0.9981545353408604, -0.05907269110882186, -0.003226884424352984]
  - [-0.030367179947128814, 0.05862475052123999, 0.9978181061738483, -0.0013521939329680548]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0]
  camera_model: ds
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [-0.2001434519418354, 0.5913457102851487, 318.1306312843463, 316.6519036618829,
    712.4531025618453, 541.9612378063473]
  resolution: [1440, 1080]
  rostopic: /fisheye_right/image_raw
)";

// An extended-unified camera as Kalibr writes it (--models eucm-none).
const char* kKalibrEucmChain = R"(cam0:
  cam_overlaps: []
  camera_model: eucm
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [0.6364, 1.0416, 190.31, 190.24, 254.93, 256.89]
  resolution: [512, 512]
  rostopic: /cam0/image_raw
)";

TEST(CamchainModels, KalibrWikiOmniChainParses) {
  const Camchain chain = ParseCamchainYaml(kKalibrWikiOmniChain, "wiki.yaml");
  ASSERT_EQ(chain.cameras.size(), 2u);
  const Camera omni = ToCamera(chain.cameras[1].intrinsics, "wiki.yaml");
  EXPECT_EQ(omni.model_id, CameraModelId::kOmniRadtan);
  // rigcal stores fx, fy, cx, cy first, then xi, then k1, k2, p1, p2.
  const std::vector<double> expected = {833.006,    830.345,    373.850,    253.749,   0.80065662,
                                        -0.33518750, 0.13211436, 0.00055967, 0.00057686};
  EXPECT_EQ(omni.params, expected);
  EXPECT_EQ(ToCamera(chain.cameras[0].intrinsics).model_id, CameraModelId::kPinholeRadtan);
}

TEST(CamchainModels, KalibrDsAndEucmChainsParse) {
  const Camchain ds = ParseCamchainYaml(kKalibrDsChain, "ds.yaml");
  ASSERT_EQ(ds.cameras.size(), 2u);
  const Camera cam1 = ToCamera(ds.cameras[1].intrinsics);
  EXPECT_EQ(cam1.model_id, CameraModelId::kDoubleSphere);
  EXPECT_EQ(cam1.params[0], 318.1306312843463);    // fx
  EXPECT_EQ(cam1.params[4], -0.2001434519418354);  // xi
  EXPECT_EQ(cam1.params[5], 0.5913457102851487);   // alpha
  ASSERT_TRUE(ds.cameras[1].T_cn_cnm1.has_value());
  EXPECT_NEAR(ds.cameras[1].T_cn_cnm1->translation.x(), -0.1982100882850154, 1e-15);

  const Camchain eucm = ParseCamchainYaml(kKalibrEucmChain, "eucm.yaml");
  const Camera cam0 = ToCamera(eucm.cameras[0].intrinsics);
  EXPECT_EQ(cam0.model_id, CameraModelId::kExtendedUnified);
  const std::vector<double> expected = {190.31, 190.24, 254.93, 256.89, 0.6364, 1.0416};
  EXPECT_EQ(cam0.params, expected);
}

TEST(CamchainModels, EveryModelRoundTripsThroughCamchainYaml) {
  const std::vector<Camera> cameras = {
      testing::EurocRadtanCamera(),          testing::Radtan5Camera(),
      testing::RationalCamera(),             testing::WideEquidistantCamera(),
      testing::OmniRadtanCamera(),           testing::OmniCamera(),
      testing::DoubleSphereFisheyeCamera(), testing::EucmFisheyeCamera()};
  Camchain chain;
  for (const Camera& camera : cameras) {
    CamchainCamera cc;
    cc.intrinsics = FromCamera(camera);
    if (!chain.cameras.empty()) cc.T_cn_cnm1 = Rigid3();
    chain.cameras.push_back(cc);
  }
  const std::string text = CamchainYamlToString(chain);
  const Camchain back = ParseCamchainYaml(text, "round_trip.yaml");
  ASSERT_EQ(back.cameras.size(), cameras.size());
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Camera camera = ToCamera(back.cameras[i].intrinsics);
    EXPECT_EQ(camera.model_id, cameras[i].model_id) << i;
    EXPECT_EQ(camera.params, cameras[i].params) << CameraModelName(cameras[i].model_id);
    EXPECT_EQ(camera.width, cameras[i].width);
    EXPECT_EQ(camera.height, cameras[i].height);
  }
  // Kalibr's names and layouts in the text.
  EXPECT_NE(text.find("camera_model: ds\n  intrinsics: [-0.18, 0.59, 235.0,"), std::string::npos)
      << text;
  EXPECT_NE(text.find("camera_model: eucm\n  intrinsics: [0.635, 1.04, 270.0,"), std::string::npos);
  EXPECT_NE(text.find("camera_model: omni\n  intrinsics: [1.15, 720.0,"), std::string::npos);
  EXPECT_NE(text.find("distortion_model: none\n  distortion_coeffs: []"), std::string::npos);
  EXPECT_NE(text.find("opencv_distortion_coeffs: [0.9, 0.25, 0.00015, -0.00025, 0.004, 1.25, "
                      "0.45, 0.03]"),
            std::string::npos);
}

TEST(CamchainModels, OpenCvModelsCarryARadtanApproximationForKalibr) {
  const Camera rational = testing::RationalCamera();
  const CameraIntrinsics in = FromCamera(rational);
  EXPECT_EQ(in.camera_model, "pinhole");
  EXPECT_EQ(in.distortion_model, "radtan");
  ASSERT_EQ(in.distortion_coeffs.size(), 4u);
  ASSERT_EQ(in.opencv_distortion_coeffs.size(), 8u);
  // The approximation is the radtan model closest to the rational one over the
  // image: what Kalibr's tools read is then far closer than the truncation to
  // (k1, k2, p1, p2) would be (k1 = 0.9 alone is a pincushion; the lens is barrel).
  Camera truncated{CameraModelId::kPinholeRadtan, rational.width, rational.height,
                   std::vector<double>(rational.params.begin(), rational.params.begin() + 8)};
  double truncation_px = 0.0;
  for (double v = 0.0; v < rational.height; v += 27.0) {
    for (double u = 0.0; u < rational.width; u += 48.0) {
      Eigen::Vector3d ray;
      ASSERT_TRUE(rational.Unproject(Eigen::Vector2d(u, v), &ray));
      truncation_px = std::max(truncation_px, (truncated.Project(ray) - Eigen::Vector2d(u, v)).norm());
    }
  }
  std::printf("[ measured ] radtan approximation of the rational test lens: k = [%.4f, %.4f, %.2e, "
              "%.2e], max %.3g px off; truncation to k1, k2, p1, p2: %.3g px off\n",
              in.distortion_coeffs[0], in.distortion_coeffs[1], in.distortion_coeffs[2],
              in.distortion_coeffs[3], in.radtan_approximation_px, truncation_px);
  EXPECT_LT(in.distortion_coeffs[0], 0.0);
  EXPECT_GE(in.radtan_approximation_px, 0.0);
  EXPECT_LT(in.radtan_approximation_px, 0.2 * truncation_px);
  Camchain chain;
  chain.cameras.push_back({in, std::nullopt, std::nullopt, std::nullopt});
  const std::string text = CamchainYamlToString(chain);
  EXPECT_NE(text.find("# Kalibr reads distortion_coeffs, its radtan approximation (up to "),
            std::string::npos)
      << text;
}

void ExpectParseError(const std::string& text, const std::string& field,
                      const std::string& problem_part) {
  try {
    ParseCamchainYaml(text, "cams.yaml");
    ADD_FAILURE() << "expected InputError for " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "cams.yaml");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem_part), std::string::npos) << e.what();
  }
}

std::string Cam0(const std::string& model, const std::string& intrinsics,
                 const std::string& distortion_model, const std::string& coeffs,
                 const std::string& extra = "") {
  return "cam0:\n  camera_model: " + model + "\n  intrinsics: " + intrinsics +
         "\n  distortion_model: " + distortion_model + "\n  distortion_coeffs: " + coeffs + "\n" +
         extra + "  resolution: [640, 480]\n";
}

TEST(CamchainModels, MalformedEntriesNameTheKeyAndTheLayout) {
  ExpectParseError(Cam0("ds", "[-0.2, 0.6, 300, 300, 320, 240]", "radtan", "[0, 0, 0, 0]"),
                   "cam0.distortion_model", "ds with none");
  ExpectParseError(Cam0("omni", "[833.0, 830.3, 373.8, 253.7]", "radtan", "[0, 0, 0, 0]"),
                   "cam0.intrinsics", "5 numbers [xi, fu, fv, pu, pv]");
  ExpectParseError(Cam0("eucm", "[0.6, 1.0, 300, 300, 320, 240]", "none", "[0.1]"),
                   "cam0.distortion_coeffs", "[] for distortion_model none");
  ExpectParseError(Cam0("kannala", "[300, 300, 320, 240]", "none", "[]"), "cam0.camera_model",
                   "accepted: pinhole, omni, ds, eucm");
  ExpectParseError(Cam0("pinhole", "[300, 300, 320, 240]", "fov", "[0.9]"), "cam0.distortion_model",
                   "pinhole with radtan, equidistant or none");
  ExpectParseError(Cam0("pinhole", "[300, 300, 320, 240]", "radtan", "[0, 0, 0, 0]",
                        "  opencv_distortion_coeffs: [0.1, 0.0, 0.0, 0.0, 0.0, 0.0]\n"),
                   "cam0.opencv_distortion_coeffs", "expected 5 numbers");
  ExpectParseError(Cam0("pinhole", "[300, 300, 320, 240]", "equidistant", "[0, 0, 0, 0]",
                        "  opencv_distortion_coeffs: [0.1, 0.0, 0.0, 0.0, 0.0]\n"),
                   "cam0.opencv_distortion_coeffs", "extends pinhole + radtan only");
  ExpectParseError(Cam0("ds", "[-0.2, 0.6, 0.0, 300, 320, 240]", "none", "[]"),
                   "cam0.intrinsics[2]", "positive focal length");
}

TEST(CamchainModels, PinholeWithoutDistortionIsRadtanWithZeros) {
  const Camchain chain =
      ParseCamchainYaml(Cam0("pinhole", "[300.0, 301.0, 320.0, 240.0]", "none", "[]"), "p.yaml");
  const Camera camera = ToCamera(chain.cameras[0].intrinsics);
  EXPECT_EQ(camera.model_id, CameraModelId::kPinholeRadtan);
  EXPECT_EQ(camera.params, (std::vector<double>{300, 301, 320, 240, 0, 0, 0, 0}));
}

}  // namespace
}  // namespace rigcal
