// haul-cyclone-peer: ROS 2 nodes played on Eclipse Cyclone DDS, for the interoperability test
// of haul-planner (which speaks Fast DDS). For a team file whose robots have interface ros2 and
// whose mocap.input is ros2, it is
//   - each robot's base driver: subscribes geometry_msgs/Twist on rt/<ns>/cmd_vel (reliable,
//     keep last 10: rclcpp's default for a subscription of depth 10), drives a kinematic robot
//     with it (a twist older than the robot's cmd_timeout_s is zero, as a base's own timeout),
//     publishes nav_msgs/Odometry on rt/<ns>/odom at 50 Hz (reliable, keep last 10);
//   - the mocap driver: geometry_msgs/PoseStamped of the payload and every robot on
//     rt/<mocap ns>/<body>/pose at 100 Hz (best effort, keep last 5, as sensor data).
// The payload moves with the robots (haul/planner/testing/team_world.h), so the planner can only
// reach its goal if both directions of the exchange work.
//
//   haul-cyclone-peer --config FILE --domain ID [--duration-s S]
//                     [--silence-odom ID | --stuck ID] [--silence-at-s S] [--idlc-type-names]
//
// --silence-odom: robot ID's odometry stops S s after the first twist (its driver died).
// --stuck: robot ID stops moving S s after the first twist (a motor fault, a blocked wheel)
// while its odometry goes on, saying it stands still.
// --idlc-type-names: register the types under idlc's own names instead of ROS 2's, which no ROS
// 2 node (and not haul-planner) matches.
// Prints, at exit, per robot: "cyclone-peer: robot N rt/..: R twists, M moving, max |v| V m/s,
// max |w| W rad/s, last twist zero|moving, L after the silence (Z zero)", the most peers each
// topic matched at once, and
// "cyclone-peer: final payload (x, y, yaw), D m from the goal". Exit 0; 2 on bad arguments;
// 1 when DDS cannot start.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/clock.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/cyclone_ros2.h"
#include "haul/idl/ros2_messages.h"
#include "haul/planner/testing/team_world.h"

namespace {

namespace r2 = haul::msg::ros2;
using haul::cyclone::Ros2Qos;


struct Args {
  std::string config;
  int domain_id = 0;
  double duration_s = 60.0;
  int silence_id = 0;  // 0: none
  int stuck_id = 0;    // 0: none
  double silence_at_s = 0.0;
  bool idlc_type_names = false;
  haul::cyclone::TypeNaming naming = haul::cyclone::TypeNaming::kRos2;
};

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags(
      "haul-cyclone-peer",
      "--config FILE --domain ID [--duration-s S]\n"
      "       [--silence-odom ID | --stuck ID] [--silence-at-s S] [--idlc-type-names]");
  flags.Text("--config", "FILE", &a->config, "team file (robots with interface ros2)")
      .Require()
      .Integer("--domain", "ID", &a->domain_id, haul::bounds::kDomainId, "DDS domain (0)")
      .Number("--duration-s", "S", &a->duration_s, haul::bounds::kDurationS,
              "stop after S seconds (60)")
      .Integer("--silence-odom", "ID", &a->silence_id, haul::bounds::kRobotId,
               "robot ID's odometry stops (its driver died)")
      .Integer("--stuck", "ID", &a->stuck_id, haul::bounds::kRobotId,
               "robot ID stops moving while its odometry goes on (a motor fault)")
      .Number("--silence-at-s", "S", &a->silence_at_s, haul::bounds::kEventTimeS,
              "when, after the first twist (0)")
      .Switch("--idlc-type-names", &a->idlc_type_names,
              "register the types under idlc's own names instead of ROS 2's")
      .Footer("exit: 0 done, 2 bad arguments or team file, 1 when DDS cannot start\n");
  return flags;
}

// What one robot's base received.
struct TwistLog {
  int received = 0;
  int moving = 0;
  double max_linear = 0.0;
  double max_angular = 0.0;
  bool last_zero = true;
  int after_silence = 0;       // twists received after the silence began
  int zero_after_silence = 0;  // of which zero
};

struct Base {
  const haul::RobotConfig* robot;
  std::unique_ptr<haul::cyclone::Reader<r2::Twist>> cmd_vel;
  std::unique_ptr<haul::cyclone::Writer<r2::Odometry>> odom;
  TwistLog log;
  uint64_t sequence = 0;
  r2::Twist last;
  int max_writers = 0;  // most cmd_vel writers matched at once
  int max_readers = 0;  // most odom readers matched at once
};

class Peer {
 public:
  Peer(const Args& args, const haul::TeamConfig& config, const haul::StopSignal& stop)
      : args_(args),
        config_(config),
        stop_(stop),
        participant_(static_cast<uint32_t>(args.domain_id)),
        world_(config, haul::Pose2{}) {
    for (const haul::RobotConfig& r : config.robots) {
      Base b{&r, nullptr, nullptr, {}, 0, {}, 0, 0};
      b.cmd_vel = std::make_unique<haul::cyclone::Reader<r2::Twist>>(
          participant_, r2::CmdVelTopic(r.ros_namespace), Ros2Qos::kDefault, args.naming);
      b.odom = std::make_unique<haul::cyclone::Writer<r2::Odometry>>(
          participant_, r2::OdomTopic(r.ros_namespace), Ros2Qos::kDefault, args.naming);
      bases_.push_back(std::move(b));
    }
    std::vector<std::string> bodies{config.payload_mocap_body};
    for (const haul::RobotConfig& r : config.robots) bodies.push_back(r.mocap_body);
    for (const std::string& body : bodies) {
      poses_.emplace(body, std::make_unique<haul::cyclone::Writer<r2::PoseStamped>>(
                               participant_, r2::PoseTopic(config.mocap.ros_namespace, body),
                               Ros2Qos::kSensorData, args.naming));
    }
  }

  void Run() {
    constexpr double kPeriodS = 0.01;
    auto next = std::chrono::steady_clock::now();
    for (int tick = 0; !stop_.Requested() && Now() < args_.duration_s; ++tick) {
      TakeTwists();
      world_.Step(kPeriodS, wall_.NowNs());
      PublishPoses();
      if (tick % 2 == 0) PublishOdometry();
      if (tick % 10 == 0) CountMatches();
      if (tick % 100 == 0) Print("t");
      next += std::chrono::milliseconds(10);
      std::this_thread::sleep_until(next);
    }
    Report();
  }

 private:
  double Now() const { return static_cast<double>(mono_.NowNs() - start_ns_) * 1e-9; }
  bool AfterSilenceStarts() const {
    return first_twist_s_ >= 0 && Now() - first_twist_s_ >= args_.silence_at_s;
  }
  bool Silenced(uint32_t id) const {
    return static_cast<int>(id) == args_.silence_id && AfterSilenceStarts();
  }
  bool Stuck(uint32_t id) const {
    return static_cast<int>(id) == args_.stuck_id && AfterSilenceStarts();
  }

  // Each twist drives its robot until the next one or the base's cmd_vel timeout.
  void TakeTwists() {
    for (Base& b : bases_) {
      for (const r2::Twist& t : b.cmd_vel->TakeAll()) {
        if (first_twist_s_ < 0) first_twist_s_ = Now();
        Record(t, &b.log);
        haul::msg::RobotCommand c;
        c.robot_id = b.robot->id;
        c.sequence_number = ++b.sequence;
        c.created_at_ns = wall_.NowNs();
        c.expires_ns = c.created_at_ns + static_cast<int64_t>(b.robot->cmd_timeout_s * 1e9);
        c.mode = haul::msg::RobotMode::kDrive;
        c.twist = {t.linear.x, t.angular.z};
        if (Stuck(b.robot->id)) world_.Freeze(b.robot->id);
        world_.Apply(c, wall_.NowNs());
        b.last = Stuck(b.robot->id) ? r2::Twist{} : t;
      }
    }
  }

  void Record(const r2::Twist& t, TwistLog* log) {
    ++log->received;
    const bool zero = t.linear.x == 0.0 && t.angular.z == 0.0 && t.linear.y == 0.0 &&
                      t.linear.z == 0.0 && t.angular.x == 0.0 && t.angular.y == 0.0;
    if (!zero) ++log->moving;
    log->last_zero = zero;
    log->max_linear = std::max(log->max_linear, std::abs(t.linear.x));
    log->max_angular = std::max(log->max_angular, std::abs(t.angular.z));
    if ((args_.silence_id != 0 || args_.stuck_id != 0) && AfterSilenceStarts()) {
      ++log->after_silence;
      if (zero) ++log->zero_after_silence;
    }
  }

  void PublishPoses() {
    const haul::msg::MocapFrame frame = world_.Frame(wall_.NowNs());
    for (const haul::msg::MocapRigidBody& body : frame.bodies) {
      r2::PoseStamped p;
      p.header.stamp = r2::TimeFromNs(wall_.NowNs());
      p.header.frame_id = "world";
      p.pose.position = {body.x_m, body.y_m, body.z_m};
      p.pose.orientation = {body.qx, body.qy, body.qz, body.qw};
      poses_.at(body.name)->Write(p);
    }
  }

  void PublishOdometry() {
    for (Base& b : bases_) {
      if (Silenced(b.robot->id)) continue;
      const haul::Pose2& X = world_.robot_W(b.robot->id);
      r2::Odometry o;
      o.header.stamp = r2::TimeFromNs(wall_.NowNs());
      o.header.frame_id = "odom";
      o.child_frame_id = "base_footprint";
      o.pose.pose.position = {X.x_m, X.y_m, 0.0};
      o.pose.pose.orientation = {0.0, 0.0, std::sin(0.5 * X.yaw_rad), std::cos(0.5 * X.yaw_rad)};
      o.twist.twist = b.last;
      b.odom->Write(o);
    }
  }

  // The most peers each topic matched at once (the planner is gone by the report).
  void CountMatches() {
    for (Base& b : bases_) {
      b.max_writers = std::max(b.max_writers, b.cmd_vel->MatchedWriters());
      b.max_readers = std::max(b.max_readers, b.odom->MatchedReaders());
    }
    int pose_readers = 0;
    for (const auto& entry : poses_) pose_readers += entry.second->MatchedReaders();
    max_pose_readers_ = std::max(max_pose_readers_, pose_readers);
  }

  void Print(const char* what) {
    const haul::Pose2 p = world_.payload_W();
    const double d = haul::Distance(haul::Position(p), haul::Position(config_.planner.goal));
    std::printf("cyclone-peer: %s %.2f s: payload (%.4f, %.4f, %.4f), %.4f m from the goal\n", what,
                Now(), p.x_m, p.y_m, p.yaw_rad, d);
    std::fflush(stdout);
  }

  void Report() {
    for (const Base& b : bases_) {
      const TwistLog& l = b.log;
      std::printf(
          "cyclone-peer: robot %u %s: %d twists, %d moving, max |v| %.3f m/s, max |w| %.3f "
          "rad/s, last twist %s, %d after the silence (%d zero); cmd_vel writers matched %d, "
          "odom readers matched %d\n",
          b.robot->id, r2::CmdVelTopic(b.robot->ros_namespace).c_str(), l.received, l.moving,
          l.max_linear, l.max_angular, l.last_zero ? "zero" : "moving", l.after_silence,
          l.zero_after_silence, b.max_writers, b.max_readers);
    }
    std::printf("cyclone-peer: pose readers matched %d over %zu topics\n", max_pose_readers_,
                poses_.size());
    Print("final payload");
  }

  const Args& args_;
  const haul::TeamConfig& config_;
  const haul::StopSignal& stop_;
  haul::cyclone::Participant participant_;
  haul::MonotonicClock mono_;
  haul::WallClock wall_;
  int64_t start_ns_ = mono_.NowNs();
  haul::planner::testing::TeamWorld world_;
  std::vector<Base> bases_;
  std::map<std::string, std::unique_ptr<haul::cyclone::Writer<r2::PoseStamped>>> poses_;
  double first_twist_s_ = -1.0;
  int max_pose_readers_ = 0;
};

// Every robot of the team file must have interface ros2.
void CheckRos2Team(const haul::TeamConfig& config) {
  for (const haul::RobotConfig& r : config.robots) {
    if (r.interface != haul::RobotInterface::kRos2) {
      throw haul::ConfigError("robot " + std::to_string(r.id) +
                              " has interface haul, expected ros2");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal& stop) {
    if (args.idlc_type_names) args.naming = haul::cyclone::TypeNaming::kIdlc;
    const haul::TeamConfig config = haul::LoadTeamConfig(args.config);
    CheckRos2Team(config);
    Peer peer(args, config, stop);  // CycloneError: exit 1
    peer.Run();
    return haul::Outcome(haul::kExitOk);
  });
}
