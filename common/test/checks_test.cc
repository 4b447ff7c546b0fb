#include "haul/common/checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace haul {
namespace {

TEST(Checks, PositiveAndNonNegativeNameTheFieldAndTheValue) {
  std::string error;
  EXPECT_TRUE(CheckPositive("robots[0].wheel_radius_m", 0.03, &error));
  EXPECT_TRUE(CheckNonNegative("sim.slip_fraction", 0.0, &error));
  EXPECT_TRUE(error.empty());
  EXPECT_FALSE(CheckPositive("robots[0].wheel_radius_m", -0.03, &error));
  EXPECT_EQ(error, "robots[0].wheel_radius_m must be a finite number > 0, got -0.03");
  EXPECT_FALSE(CheckNonNegative("sim.slip_fraction", NAN, &error));
  EXPECT_EQ(error, "sim.slip_fraction must be a finite number >= 0, got nan");
  EXPECT_FALSE(CheckPositive("dt_s", 0.0, nullptr));
}

TEST(Checks, FailWithStoresTheMessageAndFormatValueWritesNumbersShort) {
  std::string error;
  EXPECT_FALSE(FailWith(&error, "solver.num_threads must be >= 1, got 0"));
  EXPECT_EQ(error, "solver.num_threads must be >= 1, got 0");
  EXPECT_EQ(FormatValue(1e-05), "1e-05");
  EXPECT_EQ(FormatValue(8.0), "8");
}

}  // namespace
}  // namespace haul
