#include "rigcal/estimation/extrinsic_model.h"
#include "rigcal/util/enum_names.h"

namespace rigcal {

const char* ExtrinsicModelName(ExtrinsicModel model) {
  switch (model) {
    case ExtrinsicModel::kA:
      return "A";
    case ExtrinsicModel::kB:
      return "B";
    case ExtrinsicModel::kC:
      return "C";
  }
  return "?";
}

const char* ExtrinsicModelEquation(ExtrinsicModel model) {
  switch (model) {
    case ExtrinsicModel::kA:
      return "AX=B";
    case ExtrinsicModel::kB:
      return "AX=YB";
    case ExtrinsicModel::kC:
      return "AX=XB";
  }
  return "?";
}

std::optional<ExtrinsicModel> ParseExtrinsicModel(const std::string& name) {
  return ParseByName(name, {ExtrinsicModel::kA, ExtrinsicModel::kB, ExtrinsicModel::kC},
                     ExtrinsicModelName);
}

}  // namespace rigcal
