// Issue 20: results.json records how a run was made (version, command line, resolved options,
// thresholds), every run writes OUTDIR/config.yaml, and `--config` repeats the run: the outputs
// are byte-identical but for the command line. Config files and mistyped flags get one-line
// errors naming the file, the key and the closest valid name.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibrate_test_util.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/version.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using namespace calibrate_test;

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// The report without its stage times (the one part of report.html that is not a result).
std::string WithoutTimes(std::string html) {
  const size_t at = html.find("<p>Times:");
  if (at != std::string::npos) html.erase(at, html.find("</p>", at) - at);
  return html;
}

TEST(Provenance, ResultsRecordTheRunAndConfigRepeatsIt) {
  const std::string base = testing::MakeTempDir("provenance");
  const std::string first = base + "/first", second = base + "/second";
  const std::vector<std::string> args = {TestImages("stereo_aprilgrid"), "--motion-pairs",
                                         "large-rotation", "--model-c-max-frames", "50",
                                         "--threads", "2", "--out", first};
  const Outcome r = CalibrateBinary(args, base + "/first_log");
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(first + "/results.json");
  const Json& p = j["provenance"];
  EXPECT_EQ(p["rigcal_version"], Version());
  std::vector<std::string> expected_command = {"rigcal calibrate"};
  expected_command.insert(expected_command.end(), args.begin(), args.end());
  EXPECT_EQ(p["command_line"].get<std::vector<std::string>>(), expected_command);
  const Json& o = p["options"];
  EXPECT_EQ(o["dataset"], TestImages("stereo_aprilgrid"));
  EXPECT_EQ(o["target"], TestImages("stereo_aprilgrid") + "/target.yaml");  // the default, resolved
  EXPECT_EQ(o["models"], Json::array({"pinhole-radtan"}));
  EXPECT_EQ(o["model"], "auto");
  EXPECT_EQ(o["motion-pairs"], "large-rotation");
  EXPECT_EQ(o["model-c-max-frames"], 50);
  EXPECT_EQ(o["odometry"], "auto");
  EXPECT_EQ(o["board-copies"], "auto");
  EXPECT_EQ(o["tag-border"], 0);
  EXPECT_EQ(o["threads"], 2);
  EXPECT_FALSE(o.contains("out"));
  EXPECT_EQ(p["threads_used"], 2);
  EXPECT_DOUBLE_EQ(p["thresholds"]["consistency_alpha"].get<double>(), 1e-3);
  EXPECT_EQ(p["thresholds"]["model_c"]["motion_pairs"], "large-rotation");
  EXPECT_EQ(p["thresholds"]["model_c"]["max_frames"], 50);

  // The same run again from its config.yaml.
  const Outcome again =
      CalibrateBinary({"--config", first + "/config.yaml", "--out", second}, base + "/second_log");
  ASSERT_EQ(again.status, 0) << again.err;
  const Json k = ReadJson(second + "/results.json");
  EXPECT_EQ(k["provenance"]["command_line"],
            Json::array({"rigcal calibrate", "--config", first + "/config.yaml", "--out", second}));
  EXPECT_EQ(k["provenance"]["options"], o);
  for (const char* f :
       {"results.json", "camchain.yaml", "stereo_cam0_cam1.yaml", "config.yaml", "report.html"}) {
    std::string x = ReadFileToString(first + "/" + f), y = ReadFileToString(second + "/" + f);
    ASSERT_FALSE(x.empty()) << f;
    if (std::string(f) == "results.json") {
      // The command line differs; the thread count is the same (2), so only that goes.
      const auto without_command = [](std::string s) {
        const size_t at = s.find("\"command_line\": [");
        return s.erase(at, s.find(']', at) + 1 - at);
      };
      x = without_command(x), y = without_command(y);
    }
    if (std::string(f) == "report.html") x = WithoutTimes(x), y = WithoutTimes(y);
    EXPECT_TRUE(x == y) << f << " differs between the run and its repeat from config.yaml";
  }
  // A flag on the command line wins over the file.
  const std::string third = base + "/third";
  const Outcome overridden =
      Calibrate({"--config", first + "/config.yaml", "--motion-pairs", "consecutive", "--out", third});
  ASSERT_EQ(overridden.status, 0) << overridden.err;
  EXPECT_EQ(ReadJson(third + "/results.json")["provenance"]["options"]["motion-pairs"], "consecutive");
}

TEST(Provenance, ConfigFileErrorsNameTheFileAndTheKey) {
  const std::string base = testing::MakeTempDir("provenance_errors");
  const std::string config = base + "/run.yaml";
  const std::string data = TestImages("stereo_aprilgrid");
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"dataset: " + data + "\nthread: 2\n",
       config + ": 'thread': is not an option of 'rigcal calibrate' (line 2); did you mean "
                "'threads'? (accepted keys: dataset, "},
      {"dataset: " + data + "\nmotion-pairs: sideways\n",
       config + ": 'motion-pairs': is 'sideways'; expected consecutive or large-rotation"},
      {"dataset: " + data + "\nthreads: -1\n", config + ": 'threads': is -1; must be >= 0"},
      {"dataset: " + data + "\nthreads: two\n",
       config + ": 'threads': is 'two' (line 2); expected an integer"},
      {"dataset: " + data + "\nmodels:\n", config + ": 'models': has no value (line 2)"},
      {"dataset: " + data + "\nodometry: {a: 1}\n", config + ": 'odometry': holds a mapping (line 2)"},
      {"- just\n- a list\n", config + ": "},
      {"dataset: [unclosed\n", config + ": "},
  };
  for (const Case& c : cases) {
    testing::WriteTextFile(config, c.text);
    const Outcome r = Calibrate({"--config", config, "--out", base + "/out"});
    EXPECT_EQ(r.status, 2) << c.text << r.err;
    const std::string line = r.err.substr(0, r.err.find('\n'));
    EXPECT_TRUE(Contains(line, c.expected)) << "config:\n" << c.text << "error: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // The same bad value on the command line is the flag's error, not the file's.
  testing::WriteTextFile(config, "dataset: " + data + "\n");
  const Outcome flag = Calibrate({"--config", config, "--threads", "-1", "--out", base + "/out"});
  EXPECT_TRUE(Contains(flag.err, "'--threads': is -1; must be >= 0")) << flag.err;
  EXPECT_FALSE(Contains(flag.err, config)) << flag.err;
  // A missing config file.
  const Outcome missing = Calibrate({"--config", base + "/nope.yaml", "--out", base + "/out"});
  EXPECT_EQ(missing.status, 2);
  EXPECT_TRUE(Contains(missing.err, base + "/nope.yaml")) << missing.err;
  EXPECT_FALSE(fs::exists(base + "/out"));
}

TEST(Provenance, MistypedFlagSuggestsTheClosestOne) {
  const std::string out = testing::MakeTempDir("provenance_typo") + "/out";
  const Outcome r = Calibrate({TestImages("stereo_aprilgrid"), "--thread", "2", "--out", out});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(Contains(r.err, "rigcal calibrate: error: '--thread': is not an option of 'rigcal "
                              "calibrate'; did you mean '--threads'? (run 'rigcal calibrate "
                              "--help' for the list)"))
      << r.err;
  const Outcome far = Calibrate({TestImages("stereo_aprilgrid"), "--frobnicate", "--out", out});
  EXPECT_EQ(far.status, 2);
  EXPECT_TRUE(Contains(far.err, "'--frobnicate': is not an option of 'rigcal calibrate' (run"))
      << far.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace rigcal
