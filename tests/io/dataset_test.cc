#include "rigcal/io/dataset.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "rigcal/util/error.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;

class DatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir(std::string("dataset_") +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  // Creates empty files (discovery only looks at names).
  void Touch(const std::vector<std::string>& relative_paths) {
    for (const std::string& p : relative_paths) testing::WriteTextFile(dir_ + "/" + p, "");
  }
  std::string Path(const std::string& relative) const {
    return (fs::path(dir_) / relative).string();
  }

  static std::vector<std::string> FrameIds(const Dataset& d) {
    std::vector<std::string> ids;
    for (const DatasetFrame& f : d.frames) ids.push_back(f.id);
    return ids;
  }
  static bool IsSkipped(const Dataset& d, const std::string& path) {
    for (const SkippedFile& s : d.skipped) {
      if (s.path == path) return true;
    }
    return false;
  }
  // Expects DiscoverDataset(dir) to throw an InputError naming `file` and containing `text`.
  static void ExpectError(const std::string& dir, const std::string& file,
                          const std::string& text) {
    try {
      DiscoverDataset(dir);
      ADD_FAILURE() << "no error for " << dir;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }
  std::string dir_;
};

TEST_F(DatasetTest, CameraFoldersPairByStem) {
  Touch({"cam0/1.png", "cam0/2.png", "cam0/10.png", "cam0/notes.txt", "cam1/1.png", "cam1/10.png",
         "cam1/3.png", "cam0/.hidden.png", "other/5.png", "stray.png", "target.yaml", "README.md"});
  const Dataset d = DiscoverDataset(dir_);
  EXPECT_EQ(d.layout, DatasetLayout::kCameraFolders);
  ASSERT_EQ(d.NumCameras(), 2);
  EXPECT_EQ(d.cameras[0].name, "cam0");
  EXPECT_EQ(d.cameras[1].name, "cam1");
  EXPECT_EQ(d.cameras[0].folder, Path("cam0"));
  EXPECT_EQ(d.cameras[0].num_images, 3);
  EXPECT_EQ(d.cameras[1].num_images, 3);
  EXPECT_EQ(FrameIds(d), (std::vector<std::string>{"1", "2", "3", "10"}));
  EXPECT_EQ(d.frames[0].image_paths,
            (std::vector<std::string>{Path("cam0/1.png"), Path("cam1/1.png")}));
  EXPECT_TRUE(d.frames[1].HasImage(0));
  EXPECT_FALSE(d.frames[1].HasImage(1));
  EXPECT_FALSE(d.frames[2].HasImage(0));
  EXPECT_EQ(d.cameras[0].missing_frame_ids, std::vector<std::string>{"3"});
  EXPECT_EQ(d.cameras[1].missing_frame_ids, std::vector<std::string>{"2"});
  EXPECT_EQ(d.NumCompleteFrames(), 2);
  EXPECT_EQ(d.target_yaml_path, Path("target.yaml"));
  EXPECT_TRUE(IsSkipped(d, Path("cam0/notes.txt")));
  EXPECT_TRUE(IsSkipped(d, Path("cam0/.hidden.png")));
  EXPECT_TRUE(IsSkipped(d, Path("other")));
  EXPECT_TRUE(IsSkipped(d, Path("stray.png")));
  EXPECT_FALSE(IsSkipped(d, Path("README.md")));  // non-images at the top are not reported
  EXPECT_EQ(d.skipped.size(), 4u);
  const std::string summary = d.Summary();
  EXPECT_NE(summary.find("missing 1 frame(s): 3"), std::string::npos) << summary;
}

TEST_F(DatasetTest, ExtensionsAreCaseInsensitiveAndTimestampsSortByValue) {
  Touch({"cam0/1403709385487836928.PNG", "cam0/1403709385537837056.JpEg", "cam0/999.tiff",
         "cam0/a.bmp", "cam0/b.pgm", "cam0/c.ppm", "cam0/d.tif", "cam0/e.jpg", "cam0/f.gif"});
  const Dataset d = DiscoverDataset(dir_);
  EXPECT_EQ(FrameIds(d),
            (std::vector<std::string>{"999", "1403709385487836928", "1403709385537837056", "a", "b",
                                      "c", "d", "e"}));
  EXPECT_TRUE(IsSkipped(d, Path("cam0/f.gif")));
  EXPECT_TRUE(d.target_yaml_path.empty());
}

TEST_F(DatasetTest, CameraFoldersInNumericOrder) {
  for (int i = 0; i <= 11; ++i) Touch({"cam" + std::to_string(i) + "/0001.png"});
  const Dataset d = DiscoverDataset(dir_);
  ASSERT_EQ(d.NumCameras(), 12);
  for (int i = 0; i <= 11; ++i) EXPECT_EQ(d.cameras[i].name, "cam" + std::to_string(i));
  ASSERT_EQ(d.frames.size(), 1u);
  EXPECT_EQ(d.frames[0].NumImages(), 12);
}

TEST_F(DatasetTest, EurocStyleDataSubfolder) {
  Touch({"cam0/data/100.png", "cam0/data/200.png", "cam0/data.csv", "cam0/sensor.yaml",
         "cam1/data/100.png"});
  const Dataset d = DiscoverDataset(dir_);
  ASSERT_EQ(d.NumCameras(), 2);
  EXPECT_EQ(d.cameras[0].folder, Path("cam0/data"));
  EXPECT_EQ(FrameIds(d), (std::vector<std::string>{"100", "200"}));
  EXPECT_EQ(d.cameras[1].missing_frame_ids, std::vector<std::string>{"200"});
}

TEST_F(DatasetTest, DuplicateStemInOneCameraIsSkipped) {
  Touch({"cam0/a.jpg", "cam0/a.png"});
  const Dataset d = DiscoverDataset(dir_);
  ASSERT_EQ(d.frames.size(), 1u);
  EXPECT_EQ(d.frames[0].image_paths[0], Path("cam0/a.jpg"));
  EXPECT_TRUE(IsSkipped(d, Path("cam0/a.png")));
}

TEST_F(DatasetTest, FlatFolderPairsByNumberValue) {
  Touch({"left1.jpg", "left07.jpg", "right7.jpg", "right01.jpg", "right2.png", "left.jpg",
         "README.md", "target.yaml", "old/left3.jpg"});
  const Dataset d = DiscoverDataset(dir_);
  EXPECT_EQ(d.layout, DatasetLayout::kFlatPrefixed);
  ASSERT_EQ(d.NumCameras(), 2);
  EXPECT_EQ(d.cameras[0].name, "left");
  EXPECT_EQ(d.cameras[0].prefix, "left");
  EXPECT_EQ(d.cameras[1].name, "right");
  EXPECT_EQ(d.cameras[0].folder, dir_);
  EXPECT_EQ(FrameIds(d), (std::vector<std::string>{"1", "2", "7"}));
  EXPECT_EQ(d.frames[0].image_paths,
            (std::vector<std::string>{Path("left1.jpg"), Path("right01.jpg")}));
  EXPECT_EQ(d.frames[2].image_paths,
            (std::vector<std::string>{Path("left07.jpg"), Path("right7.jpg")}));
  EXPECT_EQ(d.cameras[0].missing_frame_ids, std::vector<std::string>{"2"});
  EXPECT_TRUE(IsSkipped(d, Path("left.jpg")));
  EXPECT_TRUE(IsSkipped(d, Path("old")));
  EXPECT_FALSE(IsSkipped(d, Path("README.md")));
  EXPECT_EQ(d.skipped.size(), 2u);
  EXPECT_EQ(d.target_yaml_path, Path("target.yaml"));
}

TEST_F(DatasetTest, FlatFolderSameNumberTwiceKeepsOne) {
  Touch({"left7.jpg", "left07.jpg", "right7.jpg"});
  const Dataset d = DiscoverDataset(dir_);
  ASSERT_EQ(d.frames.size(), 1u);
  // Equal values: the tie breaks by plain comparison, "07" < "7".
  EXPECT_EQ(d.frames[0].image_paths[0], Path("left07.jpg"));
  EXPECT_EQ(d.frames[0].image_paths[1], Path("right7.jpg"));
  ASSERT_EQ(d.skipped.size(), 1u);
  EXPECT_EQ(d.skipped[0].path, Path("left7.jpg"));
  EXPECT_NE(d.skipped[0].reason.find("left07.jpg"), std::string::npos) << d.skipped[0].reason;
  EXPECT_EQ(d.cameras[0].num_images, 1);
}

TEST_F(DatasetTest, FlatFolderWithPureNumbersIsOneCamera) {
  Touch({"0001.png", "0002.png", "0010.png"});
  const Dataset d = DiscoverDataset(dir_);
  ASSERT_EQ(d.NumCameras(), 1);
  EXPECT_EQ(d.cameras[0].name, "cam0");
  EXPECT_EQ(FrameIds(d), (std::vector<std::string>{"1", "2", "10"}));
}

TEST_F(DatasetTest, OtherSubfoldersAreCamerasWhenNoCamFolders) {
  Touch({"right/1.png", "left/1.png", "left/2.png", "empty/readme.txt"});
  const Dataset d = DiscoverDataset(dir_);
  EXPECT_EQ(d.layout, DatasetLayout::kOtherFolders);
  ASSERT_EQ(d.NumCameras(), 2);
  EXPECT_EQ(d.cameras[0].name, "left");
  EXPECT_EQ(d.cameras[1].name, "right");
  EXPECT_EQ(FrameIds(d), (std::vector<std::string>{"1", "2"}));
  EXPECT_TRUE(IsSkipped(d, Path("empty")));
}

TEST_F(DatasetTest, Errors) {
  ExpectError(dir_ + "/nope", dir_ + "/nope", "does not exist");
  Touch({"file.png"});
  ExpectError(Path("file.png"), Path("file.png"), "not a folder");
  const std::string empty = dir_ + "/empty";
  fs::create_directories(empty);
  ExpectError(empty, empty, "no images found");
  Touch({"text/readme.txt", "text/sub/a.csv"});
  ExpectError(dir_ + "/text", dir_ + "/text", "cam0/, cam1/");
  Touch({"gap/cam0/1.png", "gap/cam2/1.png"});
  ExpectError(dir_ + "/gap", Path("gap/cam2"), "cam1 does not");
  Touch({"nocam/cam0/1.png", "nocam/cam1/1.txt"});
  ExpectError(dir_ + "/nocam", Path("nocam/cam1"), "holds no images");
  Touch({"noprefix/left.jpg", "noprefix/right.jpg"});
  ExpectError(dir_ + "/noprefix", dir_ + "/noprefix", "PREFIX + number");
}

TEST(NaturalLess, OrdersNumbersByValue) {
  EXPECT_TRUE(NaturalLess("left2", "left10"));
  EXPECT_FALSE(NaturalLess("left10", "left2"));
  EXPECT_TRUE(NaturalLess("a", "b"));
  EXPECT_TRUE(NaturalLess("a", "a1"));
  EXPECT_TRUE(NaturalLess("9", "10"));
  EXPECT_TRUE(NaturalLess("1403709385487836928", "1403709385537837056"));
  EXPECT_TRUE(NaturalLess("cam2", "cam11"));
  // Equal values break the tie by plain comparison, so the order is total.
  EXPECT_NE(NaturalLess("07", "7"), NaturalLess("7", "07"));
  EXPECT_FALSE(NaturalLess("x7", "x7"));
}

TEST(DatasetReal, SourishgStereoFolder) {
  const std::string dir = std::string(RIGCAL_SHARED_DATA_DIR) + "/sourishg_stereo_9x6";
  if (!fs::is_directory(dir)) {
    GTEST_SKIP() << "shared data folder " << dir << " not found; skipping";
  }
  const Dataset d = DiscoverDataset(dir);
  EXPECT_EQ(d.layout, DatasetLayout::kFlatPrefixed);
  ASSERT_EQ(d.NumCameras(), 2);
  EXPECT_EQ(d.cameras[0].name, "left");
  EXPECT_EQ(d.cameras[1].name, "right");
  ASSERT_EQ(d.frames.size(), 29u);
  EXPECT_EQ(d.NumCompleteFrames(), 29);
  for (int i = 0; i < 29; ++i) {
    const DatasetFrame& f = d.frames[static_cast<size_t>(i)];
    EXPECT_EQ(f.id, std::to_string(i + 1));
    EXPECT_EQ(fs::path(f.image_paths[0]).filename(), "left" + std::to_string(i + 1) + ".jpg");
    EXPECT_EQ(fs::path(f.image_paths[1]).filename(), "right" + std::to_string(i + 1) + ".jpg");
  }
  EXPECT_TRUE(d.skipped.empty());
  EXPECT_TRUE(d.target_yaml_path.empty());
}

TEST(DatasetReal, EurocDetectionFolderHasNoImagesInCameraFolders) {
  const std::string dir = std::string(RIGCAL_SHARED_DATA_DIR) + "/euroc_cam_april";
  if (!fs::is_directory(dir)) {
    GTEST_SKIP() << "shared data folder " << dir << " not found; skipping";
  }
  // cam0/ and cam1/ hold detection CSVs, not images: a clear error, not an empty dataset.
  try {
    DiscoverDataset(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (fs::path(dir) / "cam0").string());
    EXPECT_NE(std::string(e.what()).find("no images"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigcal
