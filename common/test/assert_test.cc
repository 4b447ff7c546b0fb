#include "haul/common/assert.h"

#include <gtest/gtest.h>

#include <string>

namespace haul {
namespace {

int Halve(int even) {
  HAUL_ASSERT(even % 2 == 0, "Halve is only called with even numbers");
  return even / 2;
}

TEST(HaulAssert, PassesSilentlyAndNeverBuildsTheMessageWhenTheConditionHolds) {
  int messages_built = 0;
  const auto message = [&messages_built] {
    ++messages_built;
    return std::string("not built");
  };
  HAUL_ASSERT(Halve(4) == 2, message());
  EXPECT_EQ(messages_built, 0);
}

TEST(HaulAssertDeathTest, AbortsNamingTheFileLineConditionAndMessage) {
  EXPECT_DEATH(Halve(3),
               "assert_test\\.cc:11: HAUL_ASSERT\\(even % 2 == 0\\) failed: Halve is only called "
               "with even numbers");
}

TEST(HaulAssertDeathTest, TakesAStringMessage) {
  const std::string robot = "robot 7";
  EXPECT_DEATH(HAUL_ASSERT(robot.empty(), robot + " is not in the team"),
               "HAUL_ASSERT\\(robot.empty\\(\\)\\) failed: robot 7 is not in the team");
}

TEST(HaulUnreachableDeathTest, AbortsNamingTheFileLineAndMessage) {
  EXPECT_DEATH(HAUL_UNREACHABLE("every mode is handled above"),
               "assert_test\\.cc:[0-9]+: unreachable code reached: every mode is handled above");
}

}  // namespace
}  // namespace haul
