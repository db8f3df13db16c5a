// gtest main shared by every rigcal test. Tests that need randomness make
// their own rigcal::Random with a fixed seed (see test_util.h), so results do
// not depend on test order or filtering.
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
