#include "rigcal/calibration/calibration_report.h"

#include "rigcal/geometry/covariance_propagation.h"

namespace rigcal {

const char* ModelStatusName(ModelStatus status) {
  switch (status) {
    case ModelStatus::kOk:
      return "ok";
    case ModelStatus::kNotApplicable:
      return "not_applicable";
    case ModelStatus::kUnobservable:
      return "unobservable";
    case ModelStatus::kFailed:
      return "failed";
    case ModelStatus::kInconsistent:
      return "inconsistent";
  }
  return "failed";
}

const char* IntrinsicsStatusName(IntrinsicsStatus status) {
  switch (status) {
    case IntrinsicsStatus::kOk:
      return "ok";
    case IntrinsicsStatus::kWeak:
      return "weak";
    case IntrinsicsStatus::kUnobservable:
      return "unobservable";
    case IntrinsicsStatus::kGiven:
      return "given";
    case IntrinsicsStatus::kFailed:
      return "failed";
  }
  return "failed";
}

const ModelReport* PairReport::Model(ExtrinsicModel m) const {
  for (const ModelReport& r : models) {
    if (r.model == m) return &r;
  }
  return nullptr;
}

bool RigReport::AllConnected() const {
  for (const RigCameraPose& c : cameras) {
    if (!c.connected) return false;
  }
  return !cameras.empty();
}

bool CalibrationReport::AllPairsCalibrated() const {
  for (const PairReport& p : pairs) {
    if (!p.recommended) return false;
  }
  return !pairs.empty();
}

std::vector<std::string> CalibrationReport::Refusals() const {
  std::vector<std::string> why;
  for (const CameraReport& c : cameras) {
    if (c.intrinsics.status == IntrinsicsStatus::kUnobservable) {
      // The decisive reason (the covariance's singularity is a symptom of the others).
      const std::vector<std::string>& rs = c.intrinsics.reasons;
      std::string r = rs.empty() ? "" : rs.back();
      for (const std::string& s : rs) {
        if (s.find("one orientation") != std::string::npos ||
            s.find("no view gave a usable board pose") != std::string::npos) {
          r = s;
        }
      }
      why.push_back(c.name + "'s intrinsics are unobservable: " + r +
                    (c.intrinsics.advice.empty() ? "" : ". " + c.intrinsics.advice));
    } else if (c.intrinsics.status == IntrinsicsStatus::kFailed) {
      why.push_back(c.name + "'s intrinsics calibration failed" +
                    (c.intrinsics.reasons.empty() ? "" : ": " + c.intrinsics.reasons.front()));
    }
  }
  if (cameras.size() >= 3) {
    // A rig: a pair without a model is no refusal while the graph connects its cameras
    // otherwise; a camera the graph cannot connect is.
    for (const std::string& d : rig.diagnosis) why.push_back(d);
    return why;
  }
  for (const PairReport& p : pairs) {
    if (p.recommended || p.intrinsics_untrusted) continue;  // the camera line says why
    bool any_ok = false;
    for (const ModelReport& m : p.models) any_ok |= m.status == ModelStatus::kOk;
    if (any_ok) {  // a model was requested that the data do not support
      why.push_back(cameras.at(p.camera_a).name + " -> " + cameras.at(p.camera_b).name + ": " +
                    p.recommendation);
      continue;
    }
    std::string s = "no model of " + cameras.at(p.camera_a).name + " -> " +
                    cameras.at(p.camera_b).name + " is usable:";
    std::string cause;
    bool any = false;
    for (const ModelReport& m : p.models) {
      if (m.status == ModelStatus::kNotApplicable) continue;
      s += std::string(any ? "," : "") + " Model " + ExtrinsicModelName(m.model) + " " + ModelStatusName(m.status);
      any = true;
      if (cause.empty()) cause = m.diagnosis.empty() ? m.reason : m.diagnosis.front();
    }
    s += any ? (cause.empty() ? "" : "; " + cause) : " " + p.recommendation;
    why.push_back(s);
  }
  if (pairs.empty() && cameras.size() > 1) why.push_back("no camera pair was calibrated");
  return why;
}

Rigid3 ToCnCnm1(const EstimationResult& estimate) { return estimate.T_a_b.Inverse(); }

Matrix6d ToCnCnm1Covariance(const EstimationResult& estimate) {
  return InverseCovariance(estimate.T_a_b, estimate.cov);
}

std::optional<Rigid3> RigTransform(const CalibrationReport& report, int to, int from) {
  const RigReport& rig = report.rig;
  if (to >= static_cast<int>(rig.cameras.size()) || from >= static_cast<int>(rig.cameras.size()) ||
      !rig.cameras[to].connected || !rig.cameras[from].connected) {
    return std::nullopt;
  }
  if (from == rig.reference_camera) return rig.cameras[to].T_cam_ref;
  return rig.cameras[to].T_cam_ref * rig.cameras[from].T_cam_ref.Inverse();
}

}  // namespace rigcal
