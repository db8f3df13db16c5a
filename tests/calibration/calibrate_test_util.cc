#include "calibrate_test_util.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "rigcal/cli/calibrate_command.h"
#include "rigcal/cli/command.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/util/atomic_file.h"

namespace rigcal::calibrate_test {

Outcome Calibrate(std::vector<std::string> args) {
  args.insert(args.begin(), "calibrate");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int status = cli::RunGuarded("calibrate", cli::RunCalibrate,
                                     static_cast<int>(argv.size()), argv.data());
  return {status, ::testing::internal::GetCapturedStdout(),
          ::testing::internal::GetCapturedStderr()};
}

Outcome CalibrateBinary(const std::vector<std::string>& args, const std::string& log_prefix) {
  std::string command = "'" + std::string(RIGCAL_BINARY_DIR) + "/rigcal' calibrate";
  for (const std::string& a : args) command += " '" + a + "'";
  command += " > '" + log_prefix + ".out' 2> '" + log_prefix + ".err'";
  const int raw = std::system(command.c_str());
  const int status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  return {status, ReadFileToString(log_prefix + ".out"), ReadFileToString(log_prefix + ".err")};
}

std::string TestImages(const std::string& set) {
  return std::string(RIGCAL_TEST_IMAGES_DIR) + "/" + set;
}

std::string Rendered(const std::string& set) {
  return std::string(RIGCAL_RENDERED_DIR) + "/" + set;
}

Json ReadJson(const std::string& path) { return Json::parse(ReadFileToString(path)); }

Rigid3 JsonTransform(const Json& t) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = t[r][c].get<double>();
  }
  return Rigid3::FromMatrix(m);
}

ModelError ErrorOf(const Json& model, const Rigid3& truth) {
  const Rigid3 T = JsonTransform(model["T"]);
  const Vector6d e = LogSE3(T * truth.Inverse());
  ModelError err;
  err.trans_mm = 1e3 * (T.translation - truth.translation).norm();
  err.rot_deg = RotationDistance(T, truth) * 180.0 / M_PI;
  for (int i = 0; i < 6; ++i) {
    err.max_sigmas =
        std::max(err.max_sigmas, std::abs(e(i)) / std::sqrt(model["cov"][i][i].get<double>()));
  }
  return err;
}

Rigid3 GroundTruth(const std::string& set) {
  const Camchain gt = ReadCamchainYaml(Rendered(set) + "/groundtruth/camchain.yaml");
  return *gt.cameras.at(1).T_cn_cnm1;
}

std::vector<Rigid3> TrueRig(const std::string& set_dir) {
  const Camchain gt = ReadCamchainYaml(set_dir + "/groundtruth/camchain.yaml");
  std::vector<Rigid3> T(gt.cameras.size());
  for (size_t k = 1; k < T.size(); ++k) T[k] = *gt.cameras[k].T_cn_cnm1 * T[k - 1];
  return T;
}

PoseCheck CheckCamera(const Json& camera, const Rigid3& truth) {
  const Rigid3 T = JsonTransform(camera["T_cam_ref"]);
  const Vector6d e = LogSE3(T * truth.Inverse());
  PoseCheck c;
  c.rot_deg = e.head<3>().norm() * (180.0 / M_PI);
  c.trans_mm = 1e3 * (T * truth.Inverse()).translation.norm();
  double rot = 0, trans = 0;
  for (int i = 0; i < 3; ++i) {
    rot += camera["cov"][i][i].get<double>();
    trans += camera["cov"][i + 3][i + 3].get<double>();
  }
  c.sigma_rot_deg = std::sqrt(rot) * (180.0 / M_PI);
  c.sigma_trans_mm = 1e3 * std::sqrt(trans);
  return c;
}

}  // namespace rigcal::calibrate_test
