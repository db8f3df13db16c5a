#include "rigcal/util/closest_name.h"

#include <gtest/gtest.h>

namespace rigcal {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndTranspositions) {
  EXPECT_EQ(EditDistance("", ""), 0);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("--thread", "--threads"), 1);
  EXPECT_EQ(EditDistance("--modle", "--model"), 1);  // one transposition
  EXPECT_EQ(EditDistance("calibrate", "calibrate"), 0);
}

TEST(ClosestName, SuggestsTyposAndPrefixesOnly) {
  const std::vector<std::string> flags = {"--target", "--threads", "--model", "--models",
                                          "--motion-pairs", "--out"};
  EXPECT_EQ(ClosestName("--thread", flags), "--threads");
  EXPECT_EQ(ClosestName("--modle", flags), "--model");
  EXPECT_EQ(ClosestName("--motion", flags), "--motion-pairs");  // a prefix, 6 edits away
  EXPECT_EQ(ClosestName("--tragte", flags), "--target");
  EXPECT_EQ(ClosestName("--model", flags), "");  // a valid name needs no suggestion
  EXPECT_EQ(ClosestName("--verbose", flags), "");
  EXPECT_EQ(ClosestName("", flags), "");
  EXPECT_EQ(DidYouMean("--thread", flags), "; did you mean '--threads'?");
  EXPECT_EQ(DidYouMean("--xyz", flags), "");
}

}  // namespace
}  // namespace rigcal
