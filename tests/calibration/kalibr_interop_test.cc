// Issue 20, Kalibr interop: the camchain.yaml rigcal writes holds every key Kalibr's camchain
// reader needs, with the types it checks (its tools read the file with PyYAML, YAML 1.1), and
// a Kalibr camchain with IMU keys still reads, its rostopics kept through --intrinsics.
//
// KalibrCamchainProblems is written from Kalibr's documented camchain format: top-level keys
// cam0..cam(N-1) and nothing else (Kalibr counts the cameras by the number of keys); per
// camera camera_model (pinhole, omni, ds, eucm) with intrinsics of 4, 5, 6, 6 floats,
// distortion_model (radtan, equidistant, fov, none) with 4, 4, 1, 0 coefficients, resolution
// (2 integers) and rostopic (a string) required; T_cn_cnm1 (cameras n >= 1) and T_cam_imu
// (4x4 numbers), timeshift_cam_imu (a float) and cam_overlaps (camera numbers < N) optional.
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "calibrate_test_util.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/util/atomic_file.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using namespace calibrate_test;

// PyYAML's YAML 1.1 resolution of a plain scalar: what Python type Kalibr's isinstance sees.
bool IsYamlFloat(const YAML::Node& n) {
  static const std::regex kFloat(R"(^[-+]?([0-9][0-9_]*)?\.[0-9_]*([eE][-+][0-9]+)?$)");
  return n.IsScalar() && n.Tag() == "?" && std::regex_match(n.Scalar(), kFloat);
}
bool IsYamlInt(const YAML::Node& n) {
  static const std::regex kInt(R"(^[-+]?(0|[1-9][0-9_]*)$)");
  return n.IsScalar() && n.Tag() == "?" && std::regex_match(n.Scalar(), kInt);
}
bool IsYamlString(const YAML::Node& n) {
  if (!n.IsScalar()) return false;
  if (n.Tag() == "!") return true;  // quoted
  static const std::regex kOther(
      R"(^(~|null|Null|NULL|true|True|TRUE|false|False|FALSE|yes|Yes|YES|no|No|NO|on|On|ON|off|Off|OFF)$)");
  return !n.Scalar().empty() && !IsYamlFloat(n) && !IsYamlInt(n) &&
         !std::regex_match(n.Scalar(), kOther);
}
bool IsNumber(const YAML::Node& n) { return IsYamlFloat(n) || IsYamlInt(n); }

bool IsMatrix4(const YAML::Node& n) {
  if (!n.IsSequence() || n.size() != 4) return false;
  for (const YAML::Node& row : n) {
    if (!row.IsSequence() || row.size() != 4) return false;
    for (const YAML::Node& v : row) {
      if (!IsNumber(v)) return false;
    }
  }
  return true;
}

std::vector<std::string> KalibrCamchainProblems(const std::string& text) {
  std::vector<std::string> problems;
  const YAML::Node root = YAML::Load(text);
  if (!root.IsMap()) return {"the top level is not a mapping"};
  const int n = static_cast<int>(root.size());
  for (int i = 0; i < n; ++i) {
    const std::string name = "cam" + std::to_string(i);
    const YAML::Node cam = root[name];
    if (!cam || !cam.IsMap()) {
      problems.push_back(name + " is missing (Kalibr reads cam0..cam" + std::to_string(n - 1) + ")");
      continue;
    }
    const auto need = [&](const char* key) {
      if (!cam[key]) problems.push_back(name + "." + key + " is missing");
      return static_cast<bool>(cam[key]);
    };
    if (need("camera_model") && need("intrinsics")) {
      const std::string model = cam["camera_model"].Scalar();
      const size_t expected = model == "pinhole" ? 4 : model == "omni" ? 5
                              : model == "ds" || model == "eucm" ? 6 : 0;
      if (expected == 0) problems.push_back(name + ".camera_model '" + model + "' is unknown");
      const YAML::Node k = cam["intrinsics"];
      if (!k.IsSequence() || k.size() != expected) {
        problems.push_back(name + ".intrinsics does not have " + std::to_string(expected) + " values");
      } else {
        for (const YAML::Node& v : k) {
          if (!IsYamlFloat(v)) problems.push_back(name + ".intrinsics holds a non-float " + v.Scalar());
        }
      }
    }
    if (need("distortion_model") && need("distortion_coeffs")) {
      const std::string model = cam["distortion_model"].Scalar();
      const int expected = model == "radtan" || model == "equidistant" ? 4 : model == "fov" ? 1
                           : model == "none" ? 0 : -1;
      if (expected < 0) problems.push_back(name + ".distortion_model '" + model + "' is unknown");
      const YAML::Node d = cam["distortion_coeffs"];
      if (!d.IsSequence() || static_cast<int>(d.size()) != expected) {
        problems.push_back(name + ".distortion_coeffs does not have " + std::to_string(expected) +
                           " values");
      } else {
        for (const YAML::Node& v : d) {
          if (!IsNumber(v)) problems.push_back(name + ".distortion_coeffs holds " + v.Scalar());
        }
      }
    }
    if (need("resolution")) {
      const YAML::Node r = cam["resolution"];
      if (!r.IsSequence() || r.size() != 2 || !IsYamlInt(r[0]) || !IsYamlInt(r[1])) {
        problems.push_back(name + ".resolution is not 2 integers");
      }
    }
    if (need("rostopic") && !IsYamlString(cam["rostopic"])) {
      problems.push_back(name + ".rostopic is not a string");
    }
    if (cam["T_cn_cnm1"] && (i == 0 || !IsMatrix4(cam["T_cn_cnm1"]))) {
      problems.push_back(name + ".T_cn_cnm1 is not a 4x4 matrix of a camera n >= 1");
    }
    if (cam["T_cam_imu"] && !IsMatrix4(cam["T_cam_imu"])) {
      problems.push_back(name + ".T_cam_imu is not a 4x4 matrix");
    }
    if (cam["timeshift_cam_imu"] && !IsYamlFloat(cam["timeshift_cam_imu"])) {
      problems.push_back(name + ".timeshift_cam_imu is not a float");
    }
    if (cam["cam_overlaps"]) {
      const YAML::Node o = cam["cam_overlaps"];
      bool ok = o.IsSequence();
      for (size_t k = 0; ok && k < o.size(); ++k) ok = IsYamlInt(o[k]) && o[k].as<int>() < n;
      if (!ok) problems.push_back(name + ".cam_overlaps is not a list of camera numbers");
    }
    for (const auto& kv : cam) {
      static const std::vector<std::string> kKnown = {
          "camera_model", "intrinsics", "distortion_model", "distortion_coeffs", "resolution",
          "rostopic", "T_cn_cnm1", "T_cam_imu", "timeshift_cam_imu", "cam_overlaps"};
      const std::string key = kv.first.Scalar();
      if (std::find(kKnown.begin(), kKnown.end(), key) == kKnown.end()) {
        problems.push_back(name + "." + key + " is not a Kalibr camchain key");
      }
    }
  }
  return problems;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

// The checker is strict enough to fail on what Kalibr rejects.
TEST(KalibrCamchain, CheckerRejectsWhatKalibrRejects) {
  const std::string good =
      "cam0:\n  camera_model: pinhole\n  intrinsics: [458.6, 457.3, 367.2, 248.4]\n"
      "  distortion_model: radtan\n  distortion_coeffs: [-0.28, 0.07, 0.0002, 1.7e-05]\n"
      "  resolution: [752, 480]\n  rostopic: /cam0/image_raw\n";
  EXPECT_EQ(Join(KalibrCamchainProblems(good)), "");
  struct Case {
    std::string from, to, problem;
  };
  const std::vector<Case> cases = {
      {"  rostopic: /cam0/image_raw\n", "", "cam0.rostopic is missing"},
      {"458.6, 457.3", "458, 457.3", "non-float 458"},
      {"  rostopic: /cam0/image_raw", "  rostopic: 12", "rostopic is not a string"},
      {"[752, 480]", "[752.0, 480]", "resolution is not 2 integers"},
      {"radtan", "rational", "'rational' is unknown"},
      {"1.7e-05]", "1.7e-05, 0.1]", "does not have 4 values"},
      {"  resolution", "  extra: 1\n  resolution", "cam0.extra is not a Kalibr camchain key"},
  };
  for (const Case& c : cases) {
    std::string bad = good;
    bad.replace(bad.find(c.from), c.from.size(), c.to);
    EXPECT_NE(Join(KalibrCamchainProblems(bad)).find(c.problem), std::string::npos)
        << c.problem << "\n" << bad;
  }
  EXPECT_NE(Join(KalibrCamchainProblems(good + "imu0: {}\n")).find("cam1 is missing"),
            std::string::npos);
}

TEST(KalibrCamchain, WrittenCamchainsPassKalibrsReader) {
  // The quick start's stereo set, and the full render of the 4-camera surround rig (not
  // under ASan, where a 4-camera calibration of 40 frames takes minutes; the same writer
  // runs there on the stereo set).
  std::vector<std::string> sets = {TestImages("stereo_aprilgrid")};
#if !defined(__SANITIZE_ADDRESS__)
  sets.push_back(Rendered("surround_aprilgrid"));
#endif
  for (const std::string& set : sets) {
    const std::string out = testing::MakeTempDir("kalibr_" + fs::path(set).filename().string());
    const Outcome r = Calibrate({set, "--out", out});
    ASSERT_EQ(r.status, 0) << set << r.err;
    const std::string text = ReadFileToString(out + "/camchain.yaml");
    EXPECT_EQ(Join(KalibrCamchainProblems(text)), "") << set << "\n" << text;
    const Camchain chain = ReadCamchainYaml(out + "/camchain.yaml");
    for (size_t i = 0; i < chain.cameras.size(); ++i) {
      EXPECT_EQ(chain.cameras[i].rostopic.value_or(""), "/cam" + std::to_string(i) + "/image_raw");
    }
  }
}

// A Kalibr camchain from a camera-IMU calibration (T_cam_imu, timeshift_cam_imu, its own
// rostopics) reads as --intrinsics, and the rostopics go on into the written camchain.
TEST(KalibrCamchain, ImuCamchainReadsAndKeepsItsTopics) {
  const std::string dir = testing::MakeTempDir("kalibr_imu");
  std::string text = ReadFileToString(TestImages("stereo_aprilgrid") + "/groundtruth/camchain.yaml");
  const std::string imu =
      "  T_cam_imu:\n  - [0.0148, -0.9998, 0.0041, -0.0216]\n  - [0.9998, 0.0148, 0.0257, -0.0647]\n"
      "  - [-0.0257, 0.0045, 0.9996, 0.0098]\n  - [0.0, 0.0, 0.0, 1.0]\n"
      "  timeshift_cam_imu: -0.0011\n";
  for (const char* cam : {"cam0:\n", "cam1:\n"}) {
    const size_t at = text.find(cam) + std::string(cam).size();
    text.insert(at, std::string("  rostopic: /stereo/") + (cam[3] == '0' ? "left" : "right") +
                        "/image_raw\n" + imu);
  }
  EXPECT_EQ(Join(KalibrCamchainProblems(text)), "") << text;
  testing::WriteTextFile(dir + "/imu_camchain.yaml", text);
  const Camchain read = ReadCamchainYaml(dir + "/imu_camchain.yaml");
  ASSERT_EQ(read.cameras.size(), 2u);
  EXPECT_EQ(read.cameras[1].rostopic.value_or(""), "/stereo/right/image_raw");
  const Outcome r =
      Calibrate({TestImages("stereo_aprilgrid"), "--intrinsics", dir + "/imu_camchain.yaml",
                 "--out", dir + "/out"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Camchain written = ReadCamchainYaml(dir + "/out/camchain.yaml");
  EXPECT_EQ(written.cameras[0].rostopic.value_or(""), "/stereo/left/image_raw");
  EXPECT_EQ(written.cameras[1].rostopic.value_or(""), "/stereo/right/image_raw");
  EXPECT_EQ(Join(KalibrCamchainProblems(ReadFileToString(dir + "/out/camchain.yaml"))), "");
}

}  // namespace
}  // namespace rigcal
