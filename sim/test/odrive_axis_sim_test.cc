// The simulated ODrive axis against the codec: state changes, the setpoint followed and reported,
// an Estop latched.
#include "haul/sim/odrive_axis_sim.h"

#include <gtest/gtest.h>

#include <vector>

#include "haul/can/odrive_can_simple.h"

namespace haul::can::odrive {
namespace {

TEST(OdriveAxisSim, ClosesTheLoopFollowsInputVelAndReportsIt) {
  AxisSimOptions options;
  options.node_id = 3;
  options.vel_ramp_rev_s2 = 0.0;
  AxisSim axis(options);
  std::vector<CanFrame> out;
  axis.Advance(0, &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(DecodeHeartbeat(out[0])->axis_state, AxisState::kIdle);
  EXPECT_TRUE(axis.Handle(EncodeSetAxisState(3, AxisState::kClosedLoopControl)));
  EXPECT_FALSE(axis.Handle(EncodeSetAxisState(4, AxisState::kIdle)));
  axis.Handle(EncodeSetInputVel(3, {2.0f, 0.0f}));
  out.clear();
  axis.Advance(100000000, &out);
  EXPECT_EQ(DecodeHeartbeat(out[0])->axis_state, AxisState::kClosedLoopControl);
  EXPECT_FLOAT_EQ(DecodeEncoderEstimates(out[1])->vel_rev_s, 2.0f);
  axis.Handle(EncodeEstop(3));
  EXPECT_EQ(axis.axis_state(), AxisState::kIdle);
  EXPECT_EQ(axis.axis_error(), kAxisErrorEstopRequested);
  axis.Handle(EncodeSetAxisState(3, AxisState::kClosedLoopControl));
  EXPECT_EQ(axis.axis_state(), AxisState::kIdle) << "a latched error keeps the loop open";
}

}  // namespace
}  // namespace haul::can::odrive
