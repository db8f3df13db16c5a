// Helpers of the `rigcal calibrate` end-to-end tests: run the command as the
// binary does, find the datasets, read results.json and compare a model with
// the ground truth.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rigcal/geometry/rigid3.h"

namespace rigcal::calibrate_test {

using Json = nlohmann::json;

struct Outcome {
  int status;
  std::string out, err;
};

// `rigcal calibrate ARGS...` in-process, stdout and stderr captured.
Outcome Calibrate(std::vector<std::string> args);
// The same through the rigcal binary of this build, in a process of its own
// (what a user runs; byte-identical output is promised run to run, not for
// two runs inside one process, whose heap layouts differ). stdout and stderr
// go through `log_prefix`.out/.err.
Outcome CalibrateBinary(const std::vector<std::string>& args, const std::string& log_prefix);

// The shipped sets (their first few frames) and the full renders of the same
// scenes made at test time (tests/CMakeLists.txt fixtures).
std::string TestImages(const std::string& set);
std::string Rendered(const std::string& set);

Json ReadJson(const std::string& path);
// A 4x4 JSON matrix as a transform.
Rigid3 JsonTransform(const Json& t);

// Error of a model's T_cn_cnm1 against the truth, per tangent axis, in units
// of its own standard deviation (left perturbation: e = Log(T_est T_true^-1)).
struct ModelError {
  double trans_mm = 0, rot_deg = 0, max_sigmas = 0;
};
ModelError ErrorOf(const Json& model, const Rigid3& truth);

// T_cam1_cam0 of a rendered set's groundtruth/camchain.yaml.
Rigid3 GroundTruth(const std::string& set);

// Every camera's T_camk_cam0 of a set's groundtruth/camchain.yaml (the chain composed).
std::vector<Rigid3> TrueRig(const std::string& set_dir);

// Error of results.json's rig camera (rig.cameras[k]) against the truth, with its own sigmas
// (sqrt of the trace of the rotation and translation blocks of its covariance).
struct PoseCheck {
  double trans_mm = 0, rot_deg = 0, sigma_trans_mm = 0, sigma_rot_deg = 0;
};
PoseCheck CheckCamera(const Json& camera, const Rigid3& truth);

}  // namespace rigcal::calibrate_test
