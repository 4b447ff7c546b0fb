// haul-ros2-base: plays the ROS 2 base driver of one simulated robot with interface ros2, on
// Eclipse Cyclone DDS (a DDS implementation haul's own processes do not use, as a ROS 2 robot
// on rmw_cyclonedds would): geometry_msgs/Twist from rt/<ns>/cmd_vel drives the robot's two
// motor controllers on its CAN bus (haul-sim's virtual ODrives), nav_msgs/Odometry goes to
// rt/<ns>/odom at the robot's agent.control_rate_hz once the controllers are enabled. See
// sim/include/haul/sim/ros2_base.h for what it does with a twist.
//
//   haul-ros2-base --config TEAM.yaml --robot ID [--can SPEC] [--domain ID]
//
// Exit status: 0 stopped by SIGINT/SIGTERM, 1 runtime failure (DDS, CAN, controllers not
// enabled within agent.start_timeout_s), 2 bad arguments or team file.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "haul/can/can_bus.h"
#include "haul/common/clock.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/cyclone_ros2.h"
#include "haul/idl/ros2_messages.h"
#include "haul/sim/ros2_base.h"

namespace {


struct Args {
  std::string config;
  int robot_id = 0;
  std::string can;
  int domain_id = -1;
};

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-ros2-base", "--config TEAM.yaml --robot ID [--can SPEC] [--domain ID]");
  flags
      .Text("--config", "FILE", &a->config,
            "team file; the robot must have interface ros2 and a ros_namespace")
      .Require()
      .Integer("--robot", "ID", &a->robot_id, haul::bounds::kRobotId,
               "which robot of the team file to play")
      .Require()
      .Text("--can", "SPEC", &a->can,
            "its CAN bus (default: its can.interface): socketcan:IFACE, unixbus:NAME")
      .Integer("--domain", "ID", &a->domain_id, haul::bounds::kDomainId,
               "DDS domain = ROS_DOMAIN_ID (default: dds.domain_id of the team file)")
      .Footer(
          "exit: 0 stopped by SIGINT/SIGTERM, 1 runtime failure (DDS, CAN, controllers not\n"
          "enabled within agent.start_timeout_s), 2 bad arguments or team file\n");
  return flags;
}

void Say(uint32_t id, const std::string& line) {
  std::printf("haul-ros2-base[%u]: %s\n", id, line.c_str());
  std::fflush(stdout);
}

class Process {
 public:
  Process(const haul::TeamConfig& team, const haul::RobotConfig& robot, const Args& args,
          const haul::StopSignal& stop)
      : team_(team), robot_(robot), args_(args), stop_(stop) {}

  haul::Outcome Run() {
    const std::string bus_spec = args_.can.empty() ? robot_.can.interface : args_.can;
    haul::can::CanBusOptions bus_options;
    bus_options.filters = haul::sim::Ros2Base::ReceiveFilters(robot_);
    bus_options.receive_buffer_bytes = 64 * 1024;
    bus_ = haul::can::OpenCanBus(bus_spec, bus_options);
    base_ = std::make_unique<haul::sim::Ros2Base>(robot_, *bus_, wall_);
    const uint32_t domain =
        args_.domain_id >= 0 ? static_cast<uint32_t>(args_.domain_id) : team_.dds.domain_id;
    haul::cyclone::Participant participant(domain);
    const std::string cmd_topic = haul::msg::ros2::CmdVelTopic(robot_.ros_namespace);
    const std::string odom_topic = haul::msg::ros2::OdomTopic(robot_.ros_namespace);
    haul::cyclone::Reader<haul::msg::ros2::Twist> cmd_vel(participant, cmd_topic,
                                                          haul::cyclone::Ros2Qos::kDefault);
    haul::cyclone::Writer<haul::msg::ros2::Odometry> odom(participant, odom_topic,
                                                          haul::cyclone::Ros2Qos::kDefault);
    Say(robot_.id, "Cyclone DDS domain " + std::to_string(domain) + ": " + cmd_topic + " in, " +
                       odom_topic + " out (" + ToString(haul::cyclone::Ros2Qos::kDefault) +
                       "); CAN " + bus_spec + ", nodes " + std::to_string(robot_.can.left_node_id) +
                       " (left) / " + std::to_string(robot_.can.right_node_id) + " (right)");
    const haul::Outcome outcome = Loop(cmd_vel, odom);
    const haul::sim::Ros2BaseCounters c = base_->counters();
    Say(robot_.id, "cmd_vel: " + std::to_string(c.twists) + " used, " + std::to_string(c.clamped) +
                       " clamped, " + std::to_string(c.rejected) + " dropped");
    return outcome;
  }

 private:
  // One thread. A twist is acted on as soon as it arrives (as haul-agent acts on a command);
  // the periodic step and the odometry run at the control rate. The bus is read in the same
  // thread, every few ms and always just before a step, so a base that the host did not
  // schedule for a while reads the heartbeats that queued meanwhile before it judges a
  // controller silent.
  haul::Outcome Loop(haul::cyclone::Reader<haul::msg::ros2::Twist>& cmd_vel,
                     haul::cyclone::Writer<haul::msg::ros2::Odometry>& odom) {
    constexpr int64_t kBusPollNs = 5000000;
    const int64_t period_ns = static_cast<int64_t>(1e9 / robot_.agent.control_rate_hz);
    base_->Start(mono_.NowNs());
    bool announced = false;
    int64_t due_ns = mono_.NowNs();
    while (!stop_.Requested()) {
      const bool data = cmd_vel.WaitForData(std::min(due_ns - mono_.NowNs(), kBusPollNs));
      ReadBus();
      const int64_t now = mono_.NowNs();
      for (const haul::msg::ros2::Twist& t : cmd_vel.TakeAll()) base_->OnTwist(t, now);
      const bool due = now >= due_ns;
      if (data || due) base_->Step(now);
      if (!due) continue;
      due_ns += period_ns;
      if (due_ns <= now) due_ns = now + period_ns;  // late: no burst to catch up
      if (base_->ready()) {
        odom.Write(base_->Odometry(now));
        if (!announced) Say(robot_.id, "both controllers in closed-loop control: publishing odom");
        announced = true;
      }
      for (const std::string& line : base_->TakeLog()) Say(robot_.id, line);
      if (!base_->start_error().empty()) {
        Say(robot_.id, "start failed: " + base_->start_error());
        base_->Stop(mono_.NowNs());
        return {haul::kExitRuntime, "start failed: " + base_->start_error()};
      }
    }
    base_->Stop(mono_.NowNs());
    for (const std::string& line : base_->TakeLog()) Say(robot_.id, line);
    return haul::kExitOk;
  }

  // Every frame queued on the bus, without waiting.
  void ReadBus() {
    haul::can::CanFrame frame;
    for (;;) {
      const haul::can::ReceiveResult r = bus_->Receive(&frame, 0);
      if (r == haul::can::ReceiveResult::kFrame) {
        base_->OnFrame(frame, mono_.NowNs());
        continue;
      }
      if (r == haul::can::ReceiveResult::kError &&
          mono_.NowNs() - last_bus_error_ns_ > 1000000000) {
        Say(robot_.id, "CAN receive: " + bus_->last_error());  // at most once a second
        last_bus_error_ns_ = mono_.NowNs();
      }
      return;
    }
  }

  const haul::TeamConfig& team_;
  const haul::RobotConfig& robot_;
  const Args& args_;
  const haul::StopSignal& stop_;
  haul::MonotonicClock mono_;
  haul::WallClock wall_;
  std::unique_ptr<haul::can::CanBus> bus_;
  std::unique_ptr<haul::sim::Ros2Base> base_;
  int64_t last_bus_error_ns_ = -2000000000;
};

// The robot of --robot, which must be one with interface ros2.
const haul::RobotConfig& Ros2Robot(const haul::TeamConfig& team, const Args& args) {
  const std::string robot = "--robot " + std::to_string(args.robot_id);
  const haul::RobotConfig* r = team.FindRobot(static_cast<uint32_t>(args.robot_id));
  if (r == nullptr) throw haul::UsageError(robot + ": not in " + args.config);
  if (r->interface != haul::RobotInterface::kRos2) {
    throw haul::UsageError(robot + ": has interface haul in " + args.config +
                           " (haul-agent drives it), expected ros2");
  }
  return *r;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  // CanError, CycloneError, a bad node id: exit 1.
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal& stop) {
    const haul::TeamConfig team = haul::LoadTeamConfig(args.config);
    Process process(team, Ros2Robot(team, args), args, stop);
    return process.Run();
  });
}
