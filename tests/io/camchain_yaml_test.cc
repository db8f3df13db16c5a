#include "rigcal/io/camchain_yaml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <regex>
#include <string>

#include "rigcal/geometry/rotation.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "rigcal/util/random.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

// EuRoC's Kalibr result, as Kalibr writes it (extra keys included).
const char* const kEurocCamchain = R"(cam0:
  T_cam_imu:
  - [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975]
  - [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768]
  - [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [1]
  camera_model: pinhole
  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
  distortion_model: radtan
  intrinsics: [458.654, 457.296, 367.215, 248.375]
  resolution: [752, 480]
  rostopic: /cam0/image_raw
  timeshift_cam_imu: 0.0
cam1:
  T_cn_cnm1:
  - [0.999997256478, 0.002312067192, 0.000376008102, -0.110073808127]
  - [-0.002317135723, 0.999898048507, 0.014089835847, 0.000399121547]
  - [-0.000343393121, -0.014090668453, 0.999900662638, -0.000853702503]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0]
  camera_model: pinhole
  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.555e-05]
  distortion_model: radtan
  intrinsics: [457.587, 456.134, 379.999, 255.238]
  resolution: [752, 480]
  rostopic: /cam1/image_raw
)";

const char* const kCam0 =
    "cam0:\n"
    "  camera_model: pinhole\n"
    "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
    "  distortion_model: radtan\n"
    "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
    "  resolution: [752, 480]\n";

const char* const kIdentity =
    "  T_cn_cnm1:\n"
    "  - [1.0, 0.0, 0.0, 0.1]\n"
    "  - [0.0, 1.0, 0.0, 0.0]\n"
    "  - [0.0, 0.0, 1.0, 0.0]\n"
    "  - [0.0, 0.0, 0.0, 1.0]\n";

std::string Cam1(const std::string& body) { return "cam1:\n" + body; }

std::string Cam1Keys(const std::string& intrinsics = "[457.5, 456.1, 380.0, 255.2]",
                     const std::string& coeffs = "[-0.28, 0.07, -0.0001, -3.5e-05]",
                     const std::string& resolution = "[752, 480]",
                     const std::string& model = "radtan") {
  return "  camera_model: pinhole\n  intrinsics: " + intrinsics + "\n  distortion_model: " + model +
         "\n  distortion_coeffs: " + coeffs + "\n  resolution: " + resolution + "\n";
}

class CamchainYamlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir(std::string("camchain_yaml_") +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string Write(const std::string& text) {
    const std::string path = dir_ + "/camchain.yaml";
    testing::WriteTextFile(path, text);
    return path;
  }
  void ExpectError(const std::string& text, const std::string& field,
                   const std::string& text_in_message) {
    const std::string path = Write(text);
    try {
      ReadCamchainYaml(path);
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), path) << what;
      EXPECT_EQ(e.field(), field) << what;
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(text_in_message), std::string::npos)
          << "message lacks '" << text_in_message << "': " << what;
    }
  }
  std::string dir_;
};

TEST_F(CamchainYamlTest, ReadsKalibrCamchainIgnoringImuKeys) {
  const Camchain chain = ReadCamchainYaml(Write(kEurocCamchain));
  ASSERT_EQ(chain.cameras.size(), 2u);
  const CameraIntrinsics& cam0 = chain.cameras[0].intrinsics;
  EXPECT_EQ(cam0.camera_model, "pinhole");
  EXPECT_EQ(cam0.distortion_model, "radtan");
  EXPECT_EQ(cam0.intrinsics, (std::vector<double>{458.654, 457.296, 367.215, 248.375}));
  EXPECT_EQ(cam0.distortion_coeffs,
            (std::vector<double>{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}));
  EXPECT_EQ(cam0.width, 752);
  EXPECT_EQ(cam0.height, 480);
  EXPECT_FALSE(chain.cameras[0].T_cn_cnm1.has_value());
  ASSERT_TRUE(chain.cameras[1].T_cn_cnm1.has_value());
  EXPECT_TRUE(chain.HasAllExtrinsics());
  // T_cam1_cam0 is the inverse of the README's T_cam0_cam1: t = [0.110074, -0.000157, 0.000889].
  const Rigid3 T_cam0_cam1 = chain.cameras[1].T_cn_cnm1->Inverse();
  EXPECT_NEAR(T_cam0_cam1.translation.x(), 0.110074137800, 1e-8);
  EXPECT_NEAR(T_cam0_cam1.translation.y(), -0.000156612054, 1e-8);
  EXPECT_NEAR(T_cam0_cam1.translation.z(), 0.000889382785, 1e-8);
  EXPECT_EQ(chain.cameras[1].T_cn_cnm1->translation.x(), -0.110073808127);
}

TEST_F(CamchainYamlTest, ExtrinsicsAreOptionalForLaterCameras) {
  const Camchain chain = ReadCamchainYaml(Write(std::string(kCam0) + Cam1(Cam1Keys())));
  ASSERT_EQ(chain.cameras.size(), 2u);
  EXPECT_FALSE(chain.cameras[1].T_cn_cnm1.has_value());
  EXPECT_FALSE(chain.HasAllExtrinsics());
}

TEST_F(CamchainYamlTest, WriteReadRoundTripIsBitExact) {
  Random rng(20240607);
  Camchain chain;
  for (int n = 0; n < 3; ++n) {
    CamchainCamera camera;
    CameraIntrinsics& in = camera.intrinsics;
    in.distortion_model = n == 1 ? "equidistant" : "radtan";
    in.intrinsics = {rng.Uniform(300, 900), rng.Uniform(300, 900), rng.Uniform(200, 400),
                     rng.Uniform(100, 300)};
    in.distortion_coeffs = {rng.Uniform(-0.5, 0.5), rng.Uniform(-0.1, 0.1), 1.0 / 3.0e5,
                            -std::ldexp(1.0, -40)};
    in.width = 640 + n;
    in.height = 480;
    if (n > 0) camera.T_cn_cnm1 = testing::RandomRigid3(rng, 3.0, 0.5);
    chain.cameras.push_back(camera);
  }
  chain.cameras[0].intrinsics.intrinsics[3] = 240.0;  // integral value must stay a float in text
  const std::string path = dir_ + "/out.yaml";
  WriteCamchainYaml(path, chain);
  const std::string text = ReadFileToString(path);
  EXPECT_NE(text.find("240.0]"), std::string::npos) << text;
  // YAML 1.1 readers (PyYAML, hence Kalibr) read "1e-05" as text: every
  // exponent needs a mantissa with a '.'.
  EXPECT_FALSE(std::regex_search(text, std::regex("(^|[^0-9.])-?[0-9]+e[-+]")))
      << "exponent without a '.' mantissa:\n"
      << text;
  EXPECT_NE(text.find("e-06"), std::string::npos) << text;

  const Camchain back = ReadCamchainYaml(path);
  ASSERT_EQ(back.cameras.size(), chain.cameras.size());
  for (size_t n = 0; n < chain.cameras.size(); ++n) {
    const CameraIntrinsics& a = chain.cameras[n].intrinsics;
    const CameraIntrinsics& b = back.cameras[n].intrinsics;
    EXPECT_EQ(b.camera_model, a.camera_model);
    EXPECT_EQ(b.distortion_model, a.distortion_model);
    EXPECT_EQ(std::memcmp(a.intrinsics.data(), b.intrinsics.data(), sizeof(double) * 4), 0)
        << "cam" << n;
    ASSERT_EQ(b.distortion_coeffs.size(), 4u);
    EXPECT_EQ(
        std::memcmp(a.distortion_coeffs.data(), b.distortion_coeffs.data(), sizeof(double) * 4), 0)
        << "cam" << n;
    EXPECT_EQ(b.width, a.width);
    EXPECT_EQ(b.height, a.height);
    const std::optional<Rigid3>& ta = chain.cameras[n].T_cn_cnm1;
    const std::optional<Rigid3>& tb = back.cameras[n].T_cn_cnm1;
    ASSERT_EQ(tb.has_value(), ta.has_value());
    if (!ta) continue;
    // The 4x4 matrix is written exactly; the translation is bit-exact and the
    // rotation comes back through a quaternion, so to rounding.
    EXPECT_EQ(std::memcmp(ta->translation.data(), tb->translation.data(), sizeof(double) * 3), 0)
        << "cam" << n;
    EXPECT_LT((ta->RotationMatrix() - tb->RotationMatrix()).cwiseAbs().maxCoeff(), 1e-15)
        << "cam" << n;
  }
  // Writing what was read changes nothing but rotation rounding.
  WriteCamchainYaml(path, back);
  const Camchain again = ReadCamchainYaml(path);
  EXPECT_EQ(again.cameras[2].intrinsics.intrinsics, chain.cameras[2].intrinsics.intrinsics);
}

TEST_F(CamchainYamlTest, ExtremeNumbersRoundTripBitExact) {
  const std::vector<std::vector<double>> coeff_sets = {
      {1e-5, 0.1, -0.0, 0.0},
      {5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, -1e15},
      {123456789012345678.0, 1e-4, 9.999999999999999e-5, 0.30000000000000004},
  };
  for (const std::vector<double>& coeffs : coeff_sets) {
    Camchain chain;
    CamchainCamera camera;
    camera.intrinsics.intrinsics = {1e-3, 1e7, -5.0, 0.0};
    camera.intrinsics.distortion_coeffs = coeffs;
    camera.intrinsics.width = 1;
    camera.intrinsics.height = 1;
    chain.cameras.push_back(camera);
    const std::string text = CamchainYamlToString(chain);
    const Camchain back = ParseCamchainYaml(text, "memory");
    ASSERT_EQ(back.cameras.size(), 1u);
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(
          std::memcmp(&back.cameras[0].intrinsics.distortion_coeffs[i], &coeffs[i], sizeof(double)),
          0)
          << coeffs[i] << " in\n"
          << text;
    }
    EXPECT_EQ(back.cameras[0].intrinsics.intrinsics, camera.intrinsics.intrinsics) << text;
  }
}

TEST_F(CamchainYamlTest, WriteFailsCleanly) {
  Camchain chain;
  CamchainCamera camera;
  camera.intrinsics.intrinsics = {500, 500, 320, 240};
  camera.intrinsics.width = 640;
  camera.intrinsics.height = 480;
  chain.cameras.push_back(camera);
  EXPECT_THROW(WriteCamchainYaml(dir_ + "/missing_folder/out.yaml", chain), InputError);

  chain.cameras[0].intrinsics.width = 0;
  const std::string path = dir_ + "/bad.yaml";
  try {
    WriteCamchainYaml(path, chain);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "cam0.resolution");
  }
  EXPECT_FALSE(std::ifstream(path).good()) << "nothing may be written";

  chain.cameras[0].intrinsics.width = 640;
  chain.cameras[0].T_cn_cnm1 = Rigid3::Identity();
  EXPECT_THROW(WriteCamchainYaml(path, chain), InputError);
  EXPECT_THROW(WriteCamchainYaml(path, Camchain()), InputError);
}

TEST_F(CamchainYamlTest, RejectsSyntaxErrorsAndBadTopLevel) {
  ExpectError("cam0:\n  intrinsics: [1, 2\n", "", "line 3");
  ExpectError("", "", "empty");
  ExpectError(std::string(kCam0) + "imu0:\n  rostopic: /imu\n", "imu0", "cam0, cam1");
  ExpectError(std::string(kCam0) + "cam2:\n" + Cam1Keys(), "cam2", "cam1 is missing");
  ExpectError("cam1:\n" + Cam1Keys(), "cam1", "cam0 is missing");
  ExpectError(std::string(kCam0) + "cam01:\n" + Cam1Keys(), "cam01", "not a camera key");
  ExpectError("cam0: 5\n", "cam0", "expected a mapping");
}

TEST_F(CamchainYamlTest, RejectsMissingAndUnknownKeys) {
  ExpectError(
      "cam0:\n  camera_model: pinhole\n  distortion_model: radtan\n"
      "  distortion_coeffs: [0, 0, 0, 0]\n  resolution: [640, 480]\n",
      "cam0.intrinsics", "missing");
  ExpectError(std::string(kCam0) + "  focal: 5\n", "cam0.focal", "accepted keys");
  ExpectError(std::string(kCam0) + kIdentity, "cam0.T_cn_cnm1", "reference camera");
  ExpectError(std::string(kCam0) + "  camera_model: pinhole\n", "cam0.camera_model", "twice");
}

TEST_F(CamchainYamlTest, RejectsBadIntrinsics) {
  const std::string c0 = kCam0;
  ExpectError(c0 + Cam1(Cam1Keys("[457.5, 456.1, 380.0]")), "cam1.intrinsics", "has 3 values");
  ExpectError(c0 + Cam1(Cam1Keys("[a, 456.1, 380.0, 255]")), "cam1.intrinsics[0]",
              "expected a number");
  ExpectError(c0 + Cam1(Cam1Keys("[-457.5, 456.1, 380.0, 255]")), "cam1.intrinsics[0]",
              "positive focal length");
  ExpectError(c0 + Cam1(Cam1Keys("457.5")), "cam1.intrinsics", "4 numbers");
  ExpectError(c0 + Cam1(Cam1Keys("[457.5, 456.1, 380.0, 255]", "[0.1, 0.2, 0.3, 0.4, 0.5]")),
              "cam1.distortion_coeffs", "has 5 values");
  ExpectError(c0 + Cam1(Cam1Keys("[457.5, 456.1, 380.0, 255]", "[0.1, 0.2, 0.3, .nan]")),
              "cam1.distortion_coeffs[3]", "expected a number");
  ExpectError(c0 + Cam1(Cam1Keys("[457.5, 456.1, 380.0, 255]", "[0, 0, 0, 0]", "[752]")),
              "cam1.resolution", "2 positive integers");
  ExpectError(c0 + Cam1(Cam1Keys("[457.5, 456.1, 380.0, 255]", "[0, 0, 0, 0]", "[752.5, 480]")),
              "cam1.resolution[0]", "2 positive integers");
  ExpectError(c0 + Cam1(Cam1Keys("[457.5, 456.1, 380.0, 255]", "[0, 0, 0, 0]", "[752, -480]")),
              "cam1.resolution", "2 positive integers");
  // Kalibr's fov distortion is not supported; the error lists the pairs that are.
  ExpectError(c0 + Cam1(Cam1Keys("[457.5, 456.1, 380.0, 255]", "[0]", "[752, 480]", "fov")),
              "cam1.distortion_model", "pinhole with radtan, equidistant or none");
  // distortion_model none takes no coefficients.
  ExpectError(
      c0 + Cam1(Cam1Keys("[457.5, 456.1, 380.0, 255]", "[0, 0, 0, 0]", "[752, 480]", "none")),
      "cam1.distortion_coeffs", "expected [] for distortion_model none");
  // omni needs xi before fu, fv, pu, pv.
  std::string omni = c0;
  omni.replace(omni.find("pinhole"), 7, "omni");
  ExpectError(omni, "cam0.intrinsics", "5 numbers [xi, fu, fv, pu, pv]");
}

TEST_F(CamchainYamlTest, RejectsBadTransforms) {
  const std::string base = std::string(kCam0) + Cam1(Cam1Keys());
  ExpectError(base +
                  "  T_cn_cnm1:\n  - [1.0, 0.0, 0.0, 0.1]\n  - [0.0, 1.0, 0.0, 0.0]\n"
                  "  - [0.0, 0.0, 1.0, 0.0]\n",
              "cam1.T_cn_cnm1", "has 3 rows");
  ExpectError(base +
                  "  T_cn_cnm1:\n  - [1.0, 0.0, 0.0, 0.1]\n  - [0.0, 1.0, 0.0, 0.0]\n"
                  "  - [0.0, 0.0, 1.0, 0.0]\n  - [0.0, 0.0, 0.1, 1.0]\n",
              "cam1.T_cn_cnm1[3]", "expected [0, 0, 0, 1]");
  ExpectError(base +
                  "  T_cn_cnm1:\n  - [1.0, 0.0, 0.0, 0.1]\n  - [0.0, 1.0, 0.0]\n"
                  "  - [0.0, 0.0, 1.0, 0.0]\n  - [0.0, 0.0, 0.0, 1.0]\n",
              "cam1.T_cn_cnm1[1]", "has 3 values");
  ExpectError(base +
                  "  T_cn_cnm1:\n  - [1.0, 0.001, 0.0, 0.1]\n  - [0.0, 1.0, 0.0, 0.0]\n"
                  "  - [0.0, 0.0, 1.0, 0.0]\n  - [0.0, 0.0, 0.0, 1.0]\n",
              "cam1.T_cn_cnm1", "not a rotation");
  // A reflection is orthonormal but not a rotation.
  ExpectError(base +
                  "  T_cn_cnm1:\n  - [-1.0, 0.0, 0.0, 0.1]\n  - [0.0, 1.0, 0.0, 0.0]\n"
                  "  - [0.0, 0.0, 1.0, 0.0]\n  - [0.0, 0.0, 0.0, 1.0]\n",
              "cam1.T_cn_cnm1", "det R = -1");
  ExpectError(base + "  T_cn_cnm1: identity\n", "cam1.T_cn_cnm1", "is not a list");
  // 1e-7 off orthonormal is within the 1e-6 tolerance.
  EXPECT_NO_THROW(ReadCamchainYaml(
      Write(base + "  T_cn_cnm1:\n  - [1.0000001, 0.0, 0.0, 0.1]\n  - [0.0, 1.0, 0.0, 0.0]\n"
                   "  - [0.0, 0.0, 1.0, 0.0]\n  - [0.0, 0.0, 0.0, 1.0]\n")));
}

}  // namespace
}  // namespace rigcal
