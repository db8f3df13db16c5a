// Calibrates a dataset folder through rigcal's installed library: discover, detect,
// Calibrate(), and print the first pair's recommended model and baseline.
//   consumer DATASET
#include <cstdio>
#include <exception>

#include "rigcal/calibration/calibrate.h"
#include "rigcal/detection/dataset_detection.h"
#include "rigcal/io/dataset.h"
#include "rigcal/io/target_yaml.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer DATASET\n");
    return 2;
  }
  try {
    const rigcal::Dataset dataset = rigcal::DiscoverDataset(argv[1]);
    rigcal::CalibrationInput input;
    input.dataset = argv[1];
    input.target_file = dataset.target_yaml_path;
    input.targets = rigcal::ReadTargetYaml(input.target_file);
    rigcal::DatasetDetectionOptions detection;
    detection.show_progress = false;
    input.cameras = rigcal::DetectDataset(dataset, input.targets, detection).cameras;
    const rigcal::CalibrationReport report = rigcal::Calibrate(input, rigcal::CalibrateOptions());
    const rigcal::ModelReport* model = report.pairs.at(0).Recommended();
    if (model == nullptr) {
      std::printf("no model recommended\n");
      return 1;
    }
    const rigcal::Rigid3 T = rigcal::ToCnCnm1(model->estimate);
    std::printf("rigcal %s: %s -> %s: recommended %s, baseline_mm %.3f\n",
                report.provenance.version.c_str(), report.cameras[0].name.c_str(),
                report.cameras[1].name.c_str(), rigcal::ExtrinsicModelName(model->model),
                1000.0 * T.translation.norm());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
