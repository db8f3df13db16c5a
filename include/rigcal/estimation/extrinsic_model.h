// The paper's three geometric models of extrinsic calibration, as one type
// that every layer (estimators, calibration, reports) names them by.
#pragma once

#include <optional>
#include <string>

namespace rigcal {

enum class ExtrinsicModel {
  kA,  // AX=B:  both cameras' poses in one board's frame (a common board)
  kB,  // AX=YB: each camera's pose in its own board's frame (a second unknown, Y)
  kC,  // AX=XB: both cameras' relative motions
};

// "A", "B", "C": the model's name in files and messages (results.json keys).
const char* ExtrinsicModelName(ExtrinsicModel model);
// "AX=B", "AX=YB", "AX=XB".
const char* ExtrinsicModelEquation(ExtrinsicModel model);
// The model named `name` ("A", "B" or "C"); nullopt for anything else.
std::optional<ExtrinsicModel> ParseExtrinsicModel(const std::string& name);

}  // namespace rigcal
