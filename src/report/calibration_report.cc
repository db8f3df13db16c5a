#include "rigcal/report/calibration_report.h"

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
  }
  return "failed";
}

const ModelReport* PairReport::Model(char m) const {
  for (const ModelReport& r : models) {
    if (r.model == m) return &r;
  }
  return nullptr;
}

bool CalibrationReport::AllPairsCalibrated() const {
  for (const PairReport& p : pairs) {
    if (!p.recommended) return false;
  }
  return !pairs.empty();
}

}  // namespace rigcal
