#include "haul/common/clock.h"

#include <gtest/gtest.h>

namespace haul {
namespace {

TEST(ManualClock, MovesOnlyWhenAdvanced) {
  ManualClock clock(5);
  EXPECT_EQ(clock.NowNs(), 5);
  EXPECT_EQ(clock.NowNs(), 5);
  clock.AdvanceS(0.5);
  EXPECT_EQ(clock.NowNs(), 500000005);
  clock.SetNs(42);
  EXPECT_DOUBLE_EQ(clock.NowS(), 42e-9);
}

TEST(MonotonicClock, NeverGoesBackwards) {
  MonotonicClock clock;
  int64_t last = clock.NowNs();
  for (int i = 0; i < 10000; ++i) {
    const int64_t now = clock.NowNs();
    ASSERT_GE(now, last);
    last = now;
  }
}

TEST(WallClock, ReturnsUnixEpochNanoseconds) {
  WallClock clock;
  // After 2020-01-01 and before 2100-01-01.
  EXPECT_GT(clock.NowNs(), 1577836800LL * 1000000000LL);
  EXPECT_LT(clock.NowNs(), 4102444800LL * 1000000000LL);
}

}  // namespace
}  // namespace haul
