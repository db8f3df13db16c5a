#include "rigcal/estimation/estimation_result.h"

namespace rigcal {

const char* EstimationStatusName(EstimationStatus status) {
  switch (status) {
    case EstimationStatus::kOk:
      return "ok";
    case EstimationStatus::kUnobservable:
      return "unobservable";
    case EstimationStatus::kFailed:
      return "failed";
  }
  return "failed";
}

}  // namespace rigcal
