// ParseObservationsCsv on arbitrary text: it either returns observations or
// throws InputError (anything else escapes and is a finding). What it
// returns must satisfy observation.h's invariants, and written back by
// ObservationsToCsv read back to the same text.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rigcal/io/observation_io.h"
#include "rigcal/util/error.h"

namespace {

void CheckInvariants(const rigcal::CameraObservations& cam) {
  for (const auto& f : cam.frames) {
    if (f.frame_id.empty()) std::abort();
    for (const auto& b : f.result.boards) {
      for (size_t i = 0; i < b.corners.size(); ++i) {
        const auto& c = b.corners[i];
        if (i > 0 && !(b.corners[i - 1].corner_id < c.corner_id)) std::abort();
        if (!c.pixel.allFinite() || !c.point_in_board.allFinite()) std::abort();
        if (!(c.sigma_px > 0.0) || !std::isfinite(c.sigma_px)) std::abort();
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rigcal::CameraObservations cam;
  try {
    cam = rigcal::ParseObservationsCsv(text, "fuzz/cam0.csv", "cam0");
  } catch (const rigcal::InputError&) {
    return 0;
  }
  CheckInvariants(cam);
  const std::string written = rigcal::ObservationsToCsv(cam);
  const rigcal::CameraObservations back = rigcal::ParseObservationsCsv(written, "written", "cam0");
  if (rigcal::ObservationsToCsv(back) != written) std::abort();
  return 0;
}
