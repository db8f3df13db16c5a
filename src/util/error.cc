#include "rigcal/util/error.h"

namespace rigcal {
namespace {

std::string FormatInputError(const std::string& file, const std::string& field,
                             const std::string& problem) {
  std::string out;
  if (!file.empty()) out += file;
  if (!field.empty()) out += (out.empty() ? "" : ": ") + std::string("'") + field + "'";
  if (!out.empty()) out += ": ";
  return out + problem;
}

}  // namespace

InputError::InputError(std::string file, std::string field, std::string problem)
    : std::runtime_error(FormatInputError(file, field, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

namespace internal {

void ThrowCheckFailure(const char* file, int line, const std::string& what) {
  std::ostringstream out;
  out << file << ":" << line << ": " << what;
  throw CheckError(out.str());
}

}  // namespace internal
}  // namespace rigcal
