// `rigcal calibrate` writing into an output folder that an earlier run filled
// when the disk is full (issue 10): exit status 2 naming the file and the
// fix, and the earlier outputs survive complete and byte for byte -- never
// half old, half new. Two ways to run out of space: a tiny tmpfs (needs
// root, skipped otherwise) and RLIMIT_FSIZE (anyone: writes past the limit
// fail with EFBIG as writes to a full disk fail with ENOSPC). The second
// run uses another dataset, so that a partly replaced folder would show.
#include <sys/mount.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robustness_util.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using testing::RunCalibrate;
using testing::Snapshot;
using testing::TestImages;

bool HasTemporaries(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  }
  return false;
}

class TinyTmpfs {
 public:
  explicit TinyTmpfs(const std::string& path) : path_(path) {
    fs::create_directories(path);
    mounted_ = geteuid() == 0 && ::mount("tmpfs", path.c_str(), "tmpfs", 0, "size=1m") == 0;
  }
  ~TinyTmpfs() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }

 private:
  std::string path_;
  bool mounted_ = false;
};

// Fills the file system of `path` up, then frees `keep` bytes.
void FillUp(const std::string& path, size_t keep) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  const std::vector<char> chunk(4096, 'x');
  size_t written = 0;
  while (std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size()) written += chunk.size();
  std::fclose(f);
  fs::resize_file(path, written > keep ? written - keep : 0);
}

TEST(DiskFull, TinyTmpfsKeepsTheEarlierOutput) {
  // A run that died while the tmpfs was mounted (a sanitizer abort, a kill)
  // left it mounted, and MakeTempDir could not clear the folder: detach it.
  const std::string stale = std::string(RIGCAL_BINARY_DIR) + "/test_tmp/disk_full_tmpfs/mnt";
  if (geteuid() == 0) ::umount2(stale.c_str(), MNT_DETACH);
  const std::string dir = testing::MakeTempDir("disk_full_tmpfs");
  const TinyTmpfs tmpfs(dir + "/mnt");
  if (!tmpfs.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const std::string out = dir + "/mnt/out";
  ASSERT_EQ(RunCalibrate({TestImages("stereo_aprilgrid"), "--out", out}).status, 0);
  const auto before = Snapshot(out);
  ASSERT_EQ(before.size(), 5u);  // camchain, config, report, results, stereo
  // Room for the small YAML files but not for report.html (~100 KB).
  FillUp(dir + "/mnt/filler", 16 * 1024);
  const testing::Outcome r = RunCalibrate({TestImages("stereo_checkerboard"), "--out", out});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.ErrorLine().find(out + "/"), std::string::npos) << r.err;
  EXPECT_NE(r.ErrorLine().find("No space left on device); free disk space"), std::string::npos)
      << r.err;
  EXPECT_TRUE(Snapshot(out) == before) << "outputs of the earlier run changed";
  EXPECT_FALSE(HasTemporaries(out));
  // With space again the same command works.
  fs::remove(dir + "/mnt/filler");
  EXPECT_EQ(RunCalibrate({TestImages("stereo_checkerboard"), "--out", out}).status, 0);
  EXPECT_FALSE(Snapshot(out) == before);
}

TEST(DiskFull, FileSizeLimitKeepsTheEarlierOutput) {
  const std::string out = testing::MakeTempDir("disk_full_rlimit") + "/out";
  ASSERT_EQ(RunCalibrate({TestImages("stereo_aprilgrid"), "--out", out}).status, 0);
  const auto before = Snapshot(out);
  ASSERT_EQ(before.size(), 5u);  // camchain, config, report, results, stereo
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  rlimit limit = old_limit;
  limit.rlim_cur = 48 * 1024;  // the YAML files fit, report.html does not
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  const testing::Outcome r = RunCalibrate({TestImages("stereo_checkerboard"), "--out", out});
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.ErrorLine().find(out + "/report.html: cannot write output file (File too large)"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(Snapshot(out) == before) << "outputs of the earlier run changed";
  EXPECT_FALSE(HasTemporaries(out));
}

}  // namespace
}  // namespace rigcal
