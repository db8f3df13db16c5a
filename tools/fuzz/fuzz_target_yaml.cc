// ParseTargetYaml on arbitrary text: it either returns boards or throws
// InputError (anything else escapes and is a finding). What it returns,
// written back by TargetYamlToString, must read back to the same text.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rigcal/io/target_yaml.h"
#include "rigcal/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rigcal::TargetSet targets;
  try {
    targets = rigcal::ParseTargetYaml(text, "fuzz/target.yaml");
  } catch (const rigcal::InputError&) {
    return 0;
  }
  const std::string written = rigcal::TargetYamlToString(targets);
  const std::string again = rigcal::TargetYamlToString(rigcal::ParseTargetYaml(written, "written"));
  if (again != written) std::abort();  // the writer's output does not read back
  return 0;
}
