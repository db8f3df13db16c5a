#include "testing/test_util.h"

#include <filesystem>
#include <fstream>

#include "rigcal/geometry/rotation.h"

namespace rigcal::testing {

Eigen::Vector3d RandomRotationVector(Random& rng, double max_angle) {
  Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
  axis.normalize();
  return rng.Uniform(0.0, max_angle) * axis;
}

Rigid3 RandomRigid3(Random& rng, double max_angle, double extent) {
  const Eigen::Vector3d t(rng.Uniform(-extent, extent), rng.Uniform(-extent, extent),
                          rng.Uniform(-extent, extent));
  return Rigid3(ExpSO3(RandomRotationVector(rng, max_angle)), t);
}

std::string MakeTempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(RIGCAL_BINARY_DIR) / "test_tmp" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

void WriteTextFile(const std::string& path, const std::string& content) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << content;
}

std::string WithoutRunRecord(const std::string& results_json) {
  std::string s = results_json;
  const size_t start = s.find("\"command_line\": [");
  if (start != std::string::npos) s.erase(start, s.find(']', start) + 1 - start);
  for (const char* key : {"\"threads\": ", "\"threads_used\": "}) {
    const size_t at = s.find(key);
    if (at != std::string::npos) s.erase(at, s.find('\n', at) - at);
  }
  return s;
}

}  // namespace rigcal::testing
