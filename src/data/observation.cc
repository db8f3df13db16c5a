#include "rigcal/data/observation.h"

namespace rigcal {

const char* DetectionStatusName(DetectionStatus status) {
  switch (status) {
    case DetectionStatus::kOk:
      return "ok";
    case DetectionStatus::kNoBoard:
      return "no board";
    case DetectionStatus::kImageUnreadable:
      return "unreadable image";
  }
  return "unknown";
}

int DetectionResult::NumCorners() const {
  int n = 0;
  for (const auto& b : boards) n += b.NumCorners();
  return n;
}

}  // namespace rigcal
