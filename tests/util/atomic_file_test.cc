#include "rigcal/util/atomic_file.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "rigcal/util/error.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

TEST(AtomicFile, WritesAndReplaces) {
  const std::string dir = testing::MakeTempDir("atomic_write");
  const std::string path = dir + "/out.txt";
  WriteFileAtomically(path, "first");
  EXPECT_EQ(ReadFileToString(path), "first");
  WriteFileAtomically(path, "second");
  EXPECT_EQ(ReadFileToString(path), "second");
  // No temporary files left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, MissingFolderIsInputErrorNamingThePath) {
  const std::string path = testing::MakeTempDir("atomic_missing") + "/no/such/dir/out.txt";
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
  }
}

TEST(AtomicFile, FailedReplaceLeavesNoTemporaryAndKeepsOtherFiles) {
  // The rename onto a directory fails after the data was written: the
  // temporary file must be removed and the existing output left as it was.
  const std::string dir = testing::MakeTempDir("atomic_fail");
  const std::string path = dir + "/out.txt";
  WriteFileAtomically(path, "keep me");
  std::filesystem::create_directory(dir + "/blocker");
  EXPECT_THROW(WriteFileAtomically(dir + "/blocker", "x"), InputError);
  EXPECT_EQ(ReadFileToString(path), "keep me");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.exists();
  EXPECT_EQ(entries, 2);  // out.txt and blocker/
}

TEST(AtomicFile, ReadMissingFileIsInputError) {
  EXPECT_THROW(ReadFileToString("/nonexistent/rigcal/file"), InputError);
}

}  // namespace
}  // namespace rigcal
