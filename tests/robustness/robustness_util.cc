#include "robustness_util.h"

#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "rigcal/cli/calibrate_command.h"
#include "rigcal/util/atomic_file.h"
#include "testing/test_util.h"

namespace rigcal::testing {

namespace fs = std::filesystem;

std::string Outcome::ErrorLine() const {
  std::istringstream in(err);
  std::string line, found;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.find(": error: ") != std::string::npos) {
      found = line;
      ++n;
    }
  }
  return n == 1 ? found : "";
}

Outcome RunCommand(const std::string& name, const cli::CommandFn& fn,
                   std::vector<std::string> args) {
  args.insert(args.begin(), name);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  Outcome r;
  r.status = cli::RunGuarded(name, fn, static_cast<int>(argv.size()), argv.data());
  r.out = ::testing::internal::GetCapturedStdout();
  r.err = ::testing::internal::GetCapturedStderr();
  return r;
}

Outcome RunCalibrate(std::vector<std::string> args) {
  return RunCommand("calibrate", cli::RunCalibrate, std::move(args));
}

std::string TestImages(const std::string& set) {
  return std::string(RIGCAL_TEST_IMAGES_DIR) + "/" + set;
}

std::string CopyDataset(const std::string& set, const std::string& name) {
  const fs::path dst = fs::path(MakeTempDir(name)) / "data";
  fs::create_directories(dst);
  for (const auto& entry : fs::directory_iterator(TestImages(set))) {
    const std::string file = entry.path().filename().string();
    if (entry.is_directory() && file.rfind("cam", 0) == 0) {
      fs::copy(entry.path(), dst / file, fs::copy_options::recursive);
    } else if (file == "target.yaml") {
      fs::copy_file(entry.path(), dst / file);
    }
  }
  return dst.string();
}

std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      files[entry.path().filename().string()] = ReadFileToString(entry.path().string());
    }
  }
  return files;
}

bool AbsentOrEmpty(const std::string& dir) {
  std::error_code ec;
  return !fs::exists(dir, ec) || (fs::is_directory(dir, ec) && fs::is_empty(dir, ec));
}

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(ReadFileToString(path));
}

}  // namespace rigcal::testing
