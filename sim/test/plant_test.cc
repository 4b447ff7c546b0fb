// The plant model on explicit time: ODrive axes as the agent expects them, the watchdog and the
// faults, the kinematics, pushes, and NatNet frames read back with the NatNet decoder.
#include "haul/sim/plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "haul/can/odrive_can_simple.h"
#include "haul/common/clock.h"
#include "haul/mocap_bridge/frame_mapper.h"
#include "haul/natnet/natnet_encoder.h"
#include "haul/robot_agent/agent.h"
#include "plant_test_team.h"

namespace haul::sim {
namespace {

namespace od = can::odrive;
constexpr int64_t kMs = 1000000;

PlantScenario Scenario(const TeamConfig& team, const std::string& extra = "") {
  const bool motors = extra.find("motors:") != std::string::npos;
  return ParsePlantScenario(
      "start: [0, 0, 0]\n" + std::string(motors ? "" : "motors: {vel_ramp_rev_s2: 0}\n") + extra,
      "s.yaml", team);
}

// Drives the plant by hand: frames in, Advance, frames out, in 1 ms steps.
class PlantDriver {
 public:
  explicit PlantDriver(const std::string& extra = "", const TeamConfig& team = TwoRobots())
      : team_(team), plant_(team_, Scenario(team_, extra), {}) {}

  // Advances to `t_ns` in 1 ms steps; `each_ms` runs before every step.
  template <typename Fn>
  void RunTo(int64_t t_ns, Fn each_ms) {
    while (t_ns_ <= t_ns) {
      each_ms(t_ns_);
      out_.Clear();
      plant_.Advance(t_ns_, &out_);
      frames_.insert(frames_.end(), out_.can_frames.begin(), out_.can_frames.end());
      mocap_.insert(mocap_.end(), out_.mocap_frames.begin(), out_.mocap_frames.end());
      t_ns_ += kMs;
    }
  }
  void RunTo(int64_t t_ns) {
    RunTo(t_ns, [](int64_t) {});
  }
  // Set_Axis_State CLOSED_LOOP_CONTROL for every axis.
  void CloseLoops() {
    for (const RobotConfig& r : team_.robots) {
      plant_.HandleFrame(
          od::EncodeSetAxisState(r.can.left_node_id, od::AxisState::kClosedLoopControl));
      plant_.HandleFrame(
          od::EncodeSetAxisState(r.can.right_node_id, od::AxisState::kClosedLoopControl));
    }
  }
  // Commands robot `i`'s wheels (rad/s at the wheel) as the agent would.
  void Wheels(size_t i, double left_radps, double right_radps) {
    const RobotConfig& r = team_.robots[i];
    const auto motor = [&](double w, int dir) {
      return od::InputVel{static_cast<float>(w * r.gear_ratio * dir / (2 * kPi)), 0.0f};
    };
    plant_.HandleFrame(
        od::EncodeSetInputVel(r.can.left_node_id, motor(left_radps, r.left_direction)));
    plant_.HandleFrame(
        od::EncodeSetInputVel(r.can.right_node_id, motor(right_radps, r.right_direction)));
  }
  size_t FramesFrom(uint32_t node, size_t from = 0) const {
    size_t n = 0;
    for (size_t k = from; k < frames_.size(); ++k) n += od::NodeOf(frames_[k].id) == node;
    return n;
  }
  bool LogHas(const std::string& text) {
    for (const SimEvent& e : plant_.TakeLog()) {
      char t[32];
      std::snprintf(t, sizeof(t), "%.3f ", e.t_s);
      log_ += t + e.Text() + "\n";
    }
    return log_.find(text) != std::string::npos;
  }

  TeamConfig team_;
  Plant plant_;
  int64_t t_ns_ = 0;
  PlantOutput out_;
  std::vector<can::CanFrame> frames_;
  std::vector<mocap::FrameOfData> mocap_;
  std::string log_;
};

// A scenario made in code (not loaded against the team) is checked when the plant is made: an
// event that names a robot the team lacks is the caller's error, not a broken invariant.
TEST(PlantAxes, AnEventForARobotNotInTheTeamIsRefusedAtConstruction) {
  const TeamConfig team = TwoRobots();
  PlantScenario s = Scenario(team);
  PlantEvent e;
  e.type = PlantEventType::kControllerError;
  e.robot_id = 99;
  e.axis_error = 1;
  s.events.push_back(e);
  EXPECT_THROW(Plant(team, s, {}), std::invalid_argument);
}

TEST(PlantAxes, AnswerTheAgentsStartSequence) {
  const TeamConfig team = TwoRobots();
  can::MemoryCanHub hub;
  auto agent_bus = hub.Connect({agent::Agent::ReceiveFilters(team.robots[0])});
  auto plant_bus = hub.Connect();
  ManualClock wall(1000 * kMs);
  agent::Agent agent(team.robots[0], *agent_bus, wall);
  Plant plant(team, Scenario(team), {});
  PlantOutput out;
  agent.Start(0);
  for (int64_t t = 0; t < 500 * kMs && !agent.ready(); t += kMs) {
    can::CanFrame f;
    while (plant_bus->Receive(&f, 0) == can::ReceiveResult::kFrame) plant.HandleFrame(f);
    out.Clear();
    plant.Advance(t, &out);
    for (const can::CanFrame& frame : out.can_frames) plant_bus->Send(frame);
    while (agent_bus->Receive(&f, 0) == can::ReceiveResult::kFrame) agent.OnFrame(f, t);
    agent.Step(t);
  }
  EXPECT_TRUE(agent.ready()) << agent.start_error();
  EXPECT_EQ(plant.axis(0, WheelSide::kLeft).axis_state(), od::AxisState::kClosedLoopControl);
  EXPECT_EQ(plant.axis(0, WheelSide::kRight).controller_mode().input_mode, od::InputMode::kVelRamp);
  EXPECT_EQ(plant.axis(1, WheelSide::kLeft).axis_state(), od::AxisState::kIdle);  // not started
  PlantDriver d;  // heartbeats are cyclic: 100 ms apart
  d.CloseLoops();
  d.RunTo(250 * kMs);
  size_t heartbeats = 0;
  for (const can::CanFrame& f : d.frames_) {
    if (f.id != od::ArbitrationId(1, od::CmdId::kHeartbeat)) continue;
    ++heartbeats;
    EXPECT_EQ(od::DecodeHeartbeat(f)->axis_state, od::AxisState::kClosedLoopControl);
  }
  EXPECT_EQ(heartbeats, 3u);
}

TEST(PlantAxes, VelocityFollowsTheRamp) {
  PlantDriver d("", TwoRobots());
  Plant plant(
      d.team_,
      ParsePlantScenario("start: [0, 0, 0]\nmotors: {vel_ramp_rev_s2: 10}\n", "s.yaml", d.team_),
      {});
  PlantOutput out;
  plant.Advance(0, &out);
  plant.HandleFrame(od::EncodeSetAxisState(1, od::AxisState::kClosedLoopControl));
  plant.HandleFrame(od::EncodeSetInputVel(1, {5.0f, 0.0f}));
  for (int64_t t = kMs; t <= 250 * kMs; t += kMs) plant.Advance(t, &out);
  EXPECT_NEAR(plant.axis(0, WheelSide::kLeft).vel_rev_s(), 2.5, 1e-6);
  EXPECT_NEAR(plant.Truth().wheels_radps[0].left_radps, 2.5 * 2 * kPi, 1e-6);
  for (int64_t t = 251 * kMs; t <= 450 * kMs; t += kMs) plant.Advance(t, &out);
  EXPECT_NEAR(plant.axis(0, WheelSide::kLeft).vel_rev_s(), 4.5, 1e-6);
}

TEST(PlantAxes, WatchdogStopsTheWheelWhenSetInputVelStops) {
  PlantDriver d("motors: {vel_ramp_rev_s2: 20, watchdog_timeout_s: 0.5}\n");
  d.CloseLoops();
  d.RunTo(1000 * kMs, [&](int64_t t) {
    if (t % (20 * kMs) == 0) d.Wheels(0, 6.0, 6.0);
  });
  EXPECT_NEAR(d.plant_.Truth().wheels_radps[0].left_radps, 6.0, 1e-6);
  d.RunTo(1495 * kMs);  // last command at 1000 ms
  EXPECT_EQ(d.plant_.axis(0, WheelSide::kLeft).axis_state(), od::AxisState::kClosedLoopControl);
  EXPECT_FALSE(d.LogHas("watchdog_expired robot=1"));
  EXPECT_TRUE(d.LogHas("0.501 watchdog_expired robot=7 side=left"));  // never fed at all
  d.RunTo(1510 * kMs);
  EXPECT_EQ(d.plant_.axis(0, WheelSide::kLeft).axis_state(), od::AxisState::kIdle);
  EXPECT_EQ(d.plant_.axis(0, WheelSide::kLeft).axis_error(), kAxisErrorWatchdogTimerExpired);
  EXPECT_TRUE(d.LogHas("watchdog_expired robot=1 side=left node=1 timeout_s=0.5"));
  EXPECT_TRUE(
      d.LogHas("axis_state robot=1 side=left node=1 state=idle previous=closed_loop_control"));
  d.RunTo(2000 * kMs);  // 1 rev/s at 20 rev/s^2: stopped within 50 ms
  EXPECT_EQ(d.plant_.Truth().wheels_radps[0].left_radps, 0.0);
  EXPECT_EQ(d.plant_.Truth().wheels_radps[0].right_radps, 0.0);
}

TEST(PlantAxes, AFrameHeardDuringALateTickFeedsTheWatchdogAtItsTime) {
  PlantDriver d("motors: {watchdog_timeout_s: 0.5}\n");
  d.CloseLoops();
  d.RunTo(100 * kMs);
  // The loop stalls 0.6 s; a command heard at 690 ms is handed over before the next Advance.
  d.plant_.HandleFrame(od::EncodeSetInputVel(1, {1.0f, 0.0f}), 690 * kMs);
  d.t_ns_ = 700 * kMs;
  d.RunTo(700 * kMs);
  EXPECT_EQ(d.plant_.axis(0, WheelSide::kLeft).axis_state(), od::AxisState::kClosedLoopControl);
  EXPECT_EQ(d.plant_.axis(0, WheelSide::kRight).axis_state(), od::AxisState::kIdle);  // unfed
}

TEST(PlantAxes, ASilentControllerSendsNothing) {
  PlantDriver d("events: [{time_s: 0.5, type: controller_silent, robot: 1, side: left}]\n");
  d.RunTo(499 * kMs);
  EXPECT_GT(d.FramesFrom(1), 0u);
  const size_t mark = d.frames_.size();
  d.RunTo(2000 * kMs);
  EXPECT_EQ(d.FramesFrom(1, mark), 0u);
  EXPECT_GT(d.FramesFrom(2, mark), 100u);  // its neighbour carries on
  EXPECT_TRUE(d.LogHas("0.500 controller_silent robot=1 side=left node=1"));
}

TEST(PlantAxes, ASilenceWithADurationEndsAndTheWatchdogHasStoppedTheWheel) {
  PlantDriver d(
      "events: [{time_s: 0.1, type: controller_silent, robot: 1, side: left,"
      " duration_s: 1.0}]\n");
  d.CloseLoops();
  d.RunTo(1099 * kMs, [&](int64_t t) {
    if (t % (20 * kMs) == 0) d.Wheels(0, 3.0, 3.0);  // the agent keeps sending
  });
  EXPECT_EQ(d.plant_.axis(0, WheelSide::kLeft).axis_error(), kAxisErrorWatchdogTimerExpired);
  EXPECT_EQ(d.plant_.axis(0, WheelSide::kRight).axis_state(), od::AxisState::kClosedLoopControl);
  const size_t mark = d.frames_.size();
  d.RunTo(1300 * kMs);
  EXPECT_GT(d.FramesFrom(1, mark), 10u);
  EXPECT_TRUE(d.LogHas("1.100 controller_back robot=1 side=left node=1"));
}

TEST(PlantAxes, AnAxisErrorDropsToIdleWithTheErrorInTheHeartbeat) {
  PlantDriver d(
      "events: [{time_s: 0.3, type: controller_error, robot: 7, side: right,"
      " axis_error: 256}]\n");
  d.CloseLoops();
  d.RunTo(299 * kMs);
  EXPECT_EQ(d.plant_.axis(1, WheelSide::kRight).axis_state(), od::AxisState::kClosedLoopControl);
  const size_t mark = d.frames_.size();
  d.RunTo(500 * kMs);
  std::optional<od::Heartbeat> last;
  for (size_t k = mark; k < d.frames_.size(); ++k) {
    if (d.frames_[k].id == od::ArbitrationId(4, od::CmdId::kHeartbeat)) {
      last = od::DecodeHeartbeat(d.frames_[k]);
    }
  }
  ASSERT_TRUE(last);
  EXPECT_EQ(last->axis_state, od::AxisState::kIdle);
  EXPECT_EQ(last->axis_error, 256u);
  EXPECT_TRUE(d.LogHas("axis_error robot=7 side=right node=4 axis_error=0x00000100"));
  // A latched error refuses CLOSED_LOOP_CONTROL, as the firmware does.
  d.CloseLoops();
  EXPECT_EQ(d.plant_.axis(1, WheelSide::kRight).axis_state(), od::AxisState::kIdle);
}

TEST(PlantMotion, RobotsIntegrateTheirWheelsAndThePayloadFollows) {
  PlantDriver d;
  d.CloseLoops();
  d.RunTo(2000 * kMs, [&](int64_t) {
    d.Wheels(0, 5.0, 5.0);
    d.Wheels(1, 5.0, 5.0);
  });
  const PlantTruth truth = d.plant_.Truth();
  const double travelled = 5.0 * 0.033 * 2.0;  // r w t
  EXPECT_NEAR(truth.robots_W[0].x_m, 1.0 + travelled, 1e-3);
  EXPECT_NEAR(truth.robots_W[0].y_m, 0.5, 1e-9);
  EXPECT_NEAR(truth.robots_W[1].x_m, -1.0 + travelled, 1e-3);
  EXPECT_NEAR(truth.payload_W.x_m, travelled, 1e-3);
  EXPECT_NEAR(truth.payload_W.yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(truth.wheels_radps[1].right_radps, 5.0, 1e-6);
}

TEST(PlantMotion, APivotTurnsInPlace) {
  PlantDriver d;
  d.CloseLoops();
  d.RunTo(1000 * kMs, [&](int64_t) { d.Wheels(0, -2.0, 2.0); });
  const Pose2 X = d.plant_.Truth().robots_W[0];
  EXPECT_NEAR(X.x_m, 1.0, 1e-9);
  EXPECT_NEAR(X.y_m, 0.5, 1e-9);
  EXPECT_NEAR(X.yaw_rad, 2 * 2.0 * 0.033 / 0.287 * 1.0, 3e-3);  // 2 r w / L t
}

TEST(PlantMotion, ARemovedRobotNoLongerCarriesThePayload) {
  PlantDriver d("events: [{time_s: 0.5, type: robot_removed, robot: 7}]\n");
  d.CloseLoops();
  // After its removal robot 7 (config index 1) reverses on its own wheels while robot 1 drives
  // forward: the payload goes with robot 1, which alone carries it now.
  d.RunTo(1500 * kMs, [&](int64_t t_ns) {
    const double w = t_ns >= 500 * kMs ? 5.0 : 0.0;
    d.Wheels(0, w, w);
    d.Wheels(1, -w, -w);
  });
  EXPECT_TRUE(d.LogHas("0.500 event robot_removed robot=7"));
  const PlantTruth truth = d.plant_.Truth();
  const double travelled = 5.0 * 0.033 * 1.0;
  EXPECT_NEAR(truth.robots_W[0].x_m, 1.0 + travelled, 2e-3);
  EXPECT_NEAR(truth.robots_W[1].x_m, -1.0 - travelled, 2e-3);
  EXPECT_NEAR(truth.payload_W.x_m, travelled, 2e-3);  // not dragged back by robot 7
  EXPECT_NEAR(truth.payload_W.yaw_rad, 0.0, 1e-9);
}

TEST(PlantMotion, APushMovesThePayloadByTheVector) {
  PlantDriver d("events: [{time_s: 0.5, type: push, dx_m: 0.1, dy_m: -0.4}]\n");
  d.RunTo(499 * kMs);
  EXPECT_NEAR(d.plant_.Truth().payload_W.y_m, 0.0, 1e-9);
  d.RunTo(600 * kMs);
  const PlantTruth truth = d.plant_.Truth();
  EXPECT_NEAR(truth.payload_W.x_m, 0.1, 1e-9);
  EXPECT_NEAR(truth.payload_W.y_m, -0.4, 1e-9);
  EXPECT_NEAR(truth.robots_W[1].y_m, 0.1, 1e-9);
  EXPECT_TRUE(d.LogHas("0.500 event push dx_m=0.1 dy_m=-0.4"));
}

// A frame through the NatNet decoder and the bridge's z-up conversion.
std::vector<Pose2> DecodeToWorld(const mocap::FrameOfData& frame, const mocap::NatNetVersion& v) {
  const std::vector<uint8_t> bytes = mocap::EncodeFrameOfData(frame, v);
  mocap::NatNetPacket packet;
  const mocap::DecodeStatus status =
      mocap::DecodeNatNetPacket(bytes.data(), bytes.size(), v, &packet);
  EXPECT_TRUE(status.ok()) << status.message;
  std::vector<Pose2> poses;
  for (const mocap::RigidBodyPose& b : packet.frame.rigid_bodies) {
    EXPECT_TRUE(b.tracking_valid());
    double x = 0, y = 0, z = 0;
    mocap::ToWorld(mocap::UpAxis::kY, b.x, b.y, b.z, &x, &y, &z);
    const double yaw =
        mocap::YawFromQuaternion(mocap::ToWorld(mocap::UpAxis::kY, {b.qx, b.qy, b.qz, b.qw}));
    poses.push_back({x, y, yaw});
  }
  return poses;
}

TEST(PlantMocap, FramesDecodeToTheTruePosesInMotivesFrame) {
  for (const std::string version : {"4.1", "3.1"}) {
    PlantDriver d("mocap: {natnet_version: '" + version + "'}\n");
    d.CloseLoops();
    d.RunTo(500 * kMs, [&](int64_t) { d.Wheels(0, 3.0, 5.0); });
    ASSERT_FALSE(d.mocap_.empty());
    const mocap::FrameOfData& last = d.mocap_.back();
    EXPECT_EQ(last.rigid_bodies.size(), 3u);
    EXPECT_GT(last.rigid_bodies[0].y, 0.2f);  // Motive: y is up
    const std::vector<Pose2> poses = DecodeToWorld(last, d.plant_.natnet_version());
    const PlantTruth truth = d.plant_.Truth();  // the last frame was captured at 500 ms
    ASSERT_EQ(poses.size(), 3u);
    EXPECT_NEAR(poses[0].x_m, truth.payload_W.x_m, 1e-6);
    EXPECT_NEAR(poses[1].x_m, truth.robots_W[0].x_m, 1e-6);
    EXPECT_NEAR(poses[1].y_m, truth.robots_W[0].y_m, 1e-6);
    EXPECT_NEAR(poses[1].yaw_rad, truth.robots_W[0].yaw_rad, 1e-6);
    EXPECT_GT(truth.robots_W[0].yaw_rad, 0.05);  // it did turn
  }
  const mocap::ModelDef model = PlantDriver().plant_.model_def();
  ASSERT_EQ(model.rigid_bodies.size(), 3u);
  EXPECT_EQ(model.rigid_bodies[0].name, "payload");
  EXPECT_EQ(model.rigid_bodies[2].name, "robot7");
  EXPECT_EQ(model.rigid_bodies[2].id, 3);
}

TEST(PlantMocap, ZUpFramesPassWorldValuesThrough) {
  const Pose2 X{1.5, -0.75, 2.5};
  const mocap::RigidBodyPose b = ToMotive(MocapUpAxis::kZ, X, 0.3);
  double x = 0, y = 0, z = 0;
  mocap::ToWorld(mocap::UpAxis::kZ, b.x, b.y, b.z, &x, &y, &z);
  EXPECT_NEAR(x, 1.5, 1e-6);
  EXPECT_NEAR(y, -0.75, 1e-6);
  EXPECT_NEAR(z, 0.3, 1e-6);
  EXPECT_NEAR(mocap::YawFromQuaternion(mocap::ToWorld(mocap::UpAxis::kZ, {b.qx, b.qy, b.qz, b.qw})),
              2.5, 1e-6);
}

TEST(PlantMocap, FramesComeAt120HzAfterTheLatencyAndNotDuringADropout) {
  PlantDriver d(
      "mocap: {latency_s: 0.01}\n"
      "events: [{time_s: 1.0, type: mocap_dropout, duration_s: 0.5}]\n");
  d.RunTo(2000 * kMs);
  int in_dropout = 0, before = 0, after = 0;
  for (const mocap::FrameOfData& f : d.mocap_) {
    EXPECT_EQ(f.transmit_ticks - f.camera_mid_exposure_ticks, 10u * kMs);
    if (f.timestamp_s < 1.0)
      ++before;
    else if (f.timestamp_s < 1.5)
      ++in_dropout;
    else
      ++after;
  }
  EXPECT_EQ(before, 120);
  EXPECT_EQ(in_dropout, 0);
  EXPECT_EQ(after, 59);  // captured 1.5 .. 1.99 s (1.992 s is due at 2.002 s)
  EXPECT_EQ(d.mocap_[120].frame_number - d.mocap_[119].frame_number, 61);
  EXPECT_TRUE(d.LogHas("1.000 event mocap_dropout duration_s=0.5"));
  EXPECT_TRUE(d.LogHas("1.500 event_end mocap_dropout"));
}

TEST(PlantCan, AFloodSendsForeignFramesAtItsRate) {
  PlantDriver d("events: [{time_s: 0.2, type: can_flood, rate_hz: 2000, duration_s: 0.5}]\n");
  d.RunTo(1000 * kMs);
  size_t flood = 0;
  for (const can::CanFrame& f : d.frames_) flood += f.id == 0x7FF;
  EXPECT_EQ(flood, 1000u);
  PlantDriver late("events: [{time_s: 0.2, type: can_flood, rate_hz: 2000, duration_s: 0.5}]\n");
  PlantOutput out;
  for (int64_t t = 0; t <= 1000 * kMs; t += 70 * kMs) late.plant_.Advance(t, &out);  // late ticks
  EXPECT_EQ(late.plant_.counters().flood_frames, 1000u);
  EXPECT_EQ(d.plant_.counters().flood_frames, flood);
}

TEST(PlantCan, AFloodWithErrorEverySendsThatShareAsErrorFrames) {
  PlantDriver d(
      "events: [{time_s: 0.2, type: can_flood, rate_hz: 2000, duration_s: 0.5, error_every: 100}]\n");
  d.RunTo(1000 * kMs);
  size_t foreign = 0, errors = 0;
  for (const can::CanFrame& f : d.frames_) {
    foreign += !f.error && f.id == 0x7FF;
    if (f.error) {
      ++errors;
      EXPECT_EQ(f.id, 0x004u);      // CAN_ERR_CRTL
      EXPECT_EQ(f.data[1], 0x08);   // CAN_ERR_CRTL_TX_WARNING
    }
  }
  EXPECT_EQ(errors, 10u);  // every 100th of 1000
  EXPECT_EQ(foreign, 990u);
  EXPECT_TRUE(d.LogHas("error_every=100"));
}

TEST(PlantCan, ADropWindowLosesThatFractionOfFramesBothWays) {
  PlantDriver d("events: [{time_s: 0, type: can_drop, fraction: 0.1, duration_s: 5}]\n");
  d.RunTo(5000 * kMs, [&](int64_t t) {
    if (t % (20 * kMs) == 0) d.Wheels(0, 1.0, 1.0);
  });
  const PlantCounters c = d.plant_.counters();
  EXPECT_NEAR(static_cast<double>(c.frames_dropped_in) / c.frames_heard, 0.1, 0.03);
  const double sent = static_cast<double>(d.frames_.size());
  EXPECT_NEAR(c.frames_dropped_out / (sent + c.frames_dropped_out), 0.1, 0.02);
}

TEST(PlantTruthCsv, HeaderNamesEveryRobotInConfigOrder) {
  EXPECT_EQ(TruthCsvHeader(TwoRobots()),
            "t_s,payload_x_m,payload_y_m,payload_yaw_rad,"
            "r1_x_m,r1_y_m,r1_yaw_rad,r1_left_radps,r1_right_radps,"
            "r7_x_m,r7_y_m,r7_yaw_rad,r7_left_radps,r7_right_radps");
  PlantTruth t{1.5, {1, 2, 0.5}, {{3, 4, 0}}, {{1.25, -1.25}}};
  EXPECT_EQ(TruthCsvRow(t),
            "1.500,1.000000,2.000000,0.500000,3.000000,4.000000,0.000000,1.2500,-1.2500");
}

}  // namespace
}  // namespace haul::sim
