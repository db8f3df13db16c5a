#include "rigcal/util/error.h"

#include <gtest/gtest.h>

#include "rigcal/util/random.h"

namespace rigcal {
namespace {

TEST(InputError, MessageNamesFileFieldAndProblem) {
  const InputError e("data/target.yaml", "tagSize", "must be a positive number of metres, got -1");
  EXPECT_STREQ(e.what(), "data/target.yaml: 'tagSize': must be a positive number of metres, got -1");
  EXPECT_EQ(e.file(), "data/target.yaml");
  EXPECT_EQ(e.field(), "tagSize");
  EXPECT_STREQ(InputError("", "", "no dataset given").what(), "no dataset given");
}

TEST(Check, ThrowsWithFileAndLine) {
  try {
    RIGCAL_CHECK_EQ(1 + 1, 3) << "arithmetic";
    FAIL() << "no throw";
  } catch (const CheckError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("error_test.cc"), std::string::npos) << what;
    EXPECT_NE(what.find("(2 vs 3)"), std::string::npos) << what;
    EXPECT_NE(what.find("arithmetic"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(RIGCAL_CHECK(true) << "never");
}

TEST(Random, DeterministicAndStandardNormal) {
  Random a(7), b(7);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.Normal(), b.Normal());
  Random rng(8);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
}

}  // namespace
}  // namespace rigcal
