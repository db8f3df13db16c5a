// The whole Calibrate() on tiny observation sets: the input is two observation CSVs (one
// per camera) separated by a line "===", each of at most 4 frames, for the 6x6 AprilGrid
// of test_images/stereo_aprilgrid. Calibrate must return a report or throw InputError;
// a CheckError (an internal invariant), a crash, a sanitizer report, a hang or an
// allocation beyond -rss_limit_mb is a finding. The report must also be writable: every
// output string is built as `rigcal calibrate` builds it (this is where a failed camera
// once became an internal error).
#include <cstddef>
#include <cstdint>
#include <string>

#include "rigcal/board/board.h"
#include "rigcal/calibration/calibrate.h"
#include "rigcal/io/observation_io.h"
#include "rigcal/report/console_summary.h"
#include "rigcal/report/html_report.h"
#include "rigcal/report/results_writer.h"
#include "rigcal/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t cut = text.find("\n===\n");
  if (cut == std::string::npos) return 0;
  rigcal::CalibrationInput input;
  try {
    input.cameras.push_back(rigcal::ParseObservationsCsv(text.substr(0, cut), "fuzz/cam0.csv", "cam0"));
    input.cameras.push_back(rigcal::ParseObservationsCsv(text.substr(cut + 5), "fuzz/cam1.csv", "cam1"));
  } catch (const rigcal::InputError&) {
    return 0;
  }
  for (rigcal::CameraObservations& c : input.cameras) {
    if (c.frames.size() > 4) return 0;
    if (c.width <= 0) c.width = 752, c.height = 480;
    if (c.width > 4000 || c.height > 4000) return 0;
  }
  rigcal::AprilGridParams grid;
  grid.tag_rows = grid.tag_cols = 6;
  grid.tag_size = 0.088;
  grid.tag_spacing = 0.3;
  input.targets = rigcal::TargetSet({rigcal::MakeAprilGrid(grid, 0)});
  input.dataset = "fuzz";
  rigcal::CalibrateOptions options;
  options.odometry = rigcal::OdometrySource::kBoard;
  try {
    rigcal::CalibrationReport report = rigcal::Calibrate(input, options);
    (void)rigcal::ConsoleSummary(report);
    (void)rigcal::ResultsJsonString(report);
    (void)rigcal::HtmlReportString(report);
    if (report.Refusals().empty()) {
      (void)rigcal::CamchainYamlToString(rigcal::CamchainFromReport(report));
      for (size_t i = 0; i < report.pairs.size(); ++i) {
        (void)rigcal::StereoFileString(report, static_cast<int>(i));
      }
    }
  } catch (const rigcal::InputError&) {
  }
  return 0;
}
