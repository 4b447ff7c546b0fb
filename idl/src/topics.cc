#include "haul/idl/topics.h"

#include <atomic>
#include <mutex>

#include "mocap.h"
#include "mocapPubSubTypes.h"
#include "plan.h"
#include "planPubSubTypes.h"
#include "robot.h"
#include "robotPubSubTypes.h"
#include "topics_impl.h"

namespace haul::msg {
namespace internal {
namespace {

namespace w = haul::wire;

w::Stamp ToWireStamp(int64_t ns) {
  w::Stamp s;
  s.time_ns(ns);
  return s;
}

w::Pose2D ToWire(const Pose2& p) {
  w::Pose2D out;
  out.x_m(p.x_m);
  out.y_m(p.y_m);
  out.yaw_rad(p.yaw_rad);
  return out;
}

Pose2 FromWire(const w::Pose2D& p) { return {p.x_m(), p.y_m(), p.yaw_rad()}; }

}  // namespace

// One specialisation per message: wire type, PubSubType, default names, conversions.
template <>
struct Traits<RobotCommand> {
  using Wire = w::RobotCommand;
  using PubSub = w::RobotCommandPubSubType;
  static constexpr const char* kTopic = nullptr;  // one per robot: RobotCommandTopic(id)
  static constexpr bool kPerRobot = true;
  static constexpr const char* kName = "RobotCommand";
  static constexpr const char* kProfile = "robot_command";

  static void ToWire(const RobotCommand& m, Wire& out) {
    out.robot_id(m.robot_id);
    out.sequence_number(m.sequence_number);
    out.created_at(ToWireStamp(m.created_at_ns));
    out.mode(static_cast<w::RobotMode>(m.mode));
    w::Twist2D t;
    t.linear_mps(m.twist.linear_mps);
    t.angular_radps(m.twist.angular_radps);
    out.twist(t);
    out.target_heading_rad(m.target_heading_rad);
    out.expires_ns(m.expires_ns);
    out.source_frame_number(m.source_frame_number);
    w::LatencyStamps& l = out.latency();
    l.frame_received_ns(m.latency.frame_received_ns);
    l.frame_written_ns(m.latency.frame_written_ns);
    l.planner_received_ns(m.latency.planner_received_ns);
    l.tick_start_ns(m.latency.tick_start_ns);
    l.command_written_ns(m.latency.command_written_ns);
  }
  static RobotCommand FromWire(const Wire& in) {
    RobotCommand m;
    m.robot_id = in.robot_id();
    m.sequence_number = in.sequence_number();
    m.created_at_ns = in.created_at().time_ns();
    m.mode = static_cast<RobotMode>(static_cast<uint32_t>(in.mode()));
    m.twist = {in.twist().linear_mps(), in.twist().angular_radps()};
    m.target_heading_rad = in.target_heading_rad();
    m.expires_ns = in.expires_ns();
    m.source_frame_number = in.source_frame_number();
    const w::LatencyStamps& l = in.latency();
    m.latency = {l.frame_received_ns(), l.frame_written_ns(), l.planner_received_ns(),
                 l.tick_start_ns(), l.command_written_ns()};
    return m;
  }
};

template <>
struct Traits<RobotStatus> {
  using Wire = w::RobotStatus;
  using PubSub = w::RobotStatusPubSubType;
  static constexpr const char* kTopic = nullptr;  // one per robot: RobotStatusTopic(id)
  static constexpr bool kPerRobot = true;
  static constexpr const char* kName = "RobotStatus";
  static constexpr const char* kProfile = "robot_status";

  static void ToWire(const RobotStatus& m, Wire& out) {
    out.robot_id(m.robot_id);
    out.created_at(ToWireStamp(m.created_at_ns));
    out.state(static_cast<w::RobotAgentState>(m.state));
    out.fault_bits(m.fault_bits);
    out.left_wheel_radps(m.left_wheel_radps);
    out.right_wheel_radps(m.right_wheel_radps);
    out.odom_pose(internal::ToWire(m.odom_pose));
    out.last_command_sequence(m.last_command_sequence);
    out.command_age_ns(m.command_age_ns);
    w::CommandCounts& c = out.commands();
    c.accepted(m.commands.accepted);
    c.malformed(m.commands.malformed);
    c.out_of_range(m.commands.out_of_range);
    c.expired(m.commands.expired);
    c.out_of_sequence(m.commands.out_of_sequence);
    c.other_robot(m.commands.other_robot);
  }
  static RobotStatus FromWire(const Wire& in) {
    RobotStatus m;
    m.robot_id = in.robot_id();
    m.created_at_ns = in.created_at().time_ns();
    m.state = static_cast<AgentState>(static_cast<uint32_t>(in.state()));
    m.fault_bits = in.fault_bits();
    m.left_wheel_radps = in.left_wheel_radps();
    m.right_wheel_radps = in.right_wheel_radps();
    m.odom_pose = internal::FromWire(in.odom_pose());
    m.last_command_sequence = in.last_command_sequence();
    m.command_age_ns = in.command_age_ns();
    const w::CommandCounts& c = in.commands();
    m.commands = {c.accepted(), c.malformed(), c.out_of_range(), c.expired(), c.out_of_sequence(),
                  c.other_robot()};
    return m;
  }
};

template <>
struct Traits<MocapFrame> {
  using Wire = w::MocapFrame;
  using PubSub = w::MocapFramePubSubType;
  static constexpr const char* kTopic = kMocapFrameTopic;
  static constexpr bool kPerRobot = false;
  static constexpr const char* kName = "MocapFrame";
  static constexpr const char* kProfile = "mocap_frame";

  static void ToWire(const MocapFrame& m, Wire& out) {
    out.frame_number(m.frame_number);
    out.capture_time(ToWireStamp(m.capture_time_ns));
    out.received_time(ToWireStamp(m.received_time_ns));
    out.written_time(ToWireStamp(m.written_time_ns));
    std::vector<w::MocapRigidBody> bodies(m.bodies.size());
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      const MocapRigidBody& b = m.bodies[i];
      w::MocapRigidBody& o = bodies[i];
      o.id(b.id);
      o.name(b.name);
      o.x_m(b.x_m), o.y_m(b.y_m), o.z_m(b.z_m);
      o.qx(b.qx), o.qy(b.qy), o.qz(b.qz), o.qw(b.qw);
      o.mean_marker_error_m(b.mean_marker_error_m);
      o.tracking_valid(b.tracking_valid);
    }
    out.bodies(std::move(bodies));
  }
  static MocapFrame FromWire(const Wire& in) {
    MocapFrame m;
    m.frame_number = in.frame_number();
    m.capture_time_ns = in.capture_time().time_ns();
    m.received_time_ns = in.received_time().time_ns();
    m.written_time_ns = in.written_time().time_ns();
    for (const w::MocapRigidBody& b : in.bodies()) {
      m.bodies.push_back({b.id(), b.name(), b.x_m(), b.y_m(), b.z_m(), b.qx(), b.qy(), b.qz(),
                          b.qw(), b.mean_marker_error_m(), b.tracking_valid()});
    }
    return m;
  }
};

template <>
struct Traits<PlanStatus> {
  using Wire = w::PlanStatus;
  using PubSub = w::PlanStatusPubSubType;
  static constexpr const char* kTopic = kPlanStatusTopic;
  static constexpr bool kPerRobot = false;
  static constexpr const char* kName = "PlanStatus";
  static constexpr const char* kProfile = "plan_status";

  static void ToWire(const PlanStatus& m, Wire& out) {
    out.created_at(ToWireStamp(m.created_at_ns));
    out.step(m.step);
    out.total_steps(m.total_steps);
    out.measured_pose(internal::ToWire(m.measured_pose));
    std::vector<w::Pose2D> poses;
    poses.reserve(m.horizon_poses.size());
    for (const Pose2& p : m.horizon_poses) poses.push_back(internal::ToWire(p));
    out.horizon_poses(std::move(poses));
    out.solve_time_ms(m.solve_time_ms);
    out.tick_time_ms(m.tick_time_ms);
    out.iterations(m.iterations);
    out.final_cost(m.final_cost);
    out.termination(static_cast<w::PlanTermination>(m.termination));
    out.distance_to_goal_m(m.distance_to_goal_m);
    out.detail(m.detail);
    out.mocap_frame_number(m.mocap_frame_number);
    out.planner_started_at(ToWireStamp(m.planner_started_at_ns));
    out.state_since(ToWireStamp(m.state_since_ns));
  }
  static PlanStatus FromWire(const Wire& in) {
    PlanStatus m;
    m.created_at_ns = in.created_at().time_ns();
    m.step = in.step();
    m.total_steps = in.total_steps();
    m.measured_pose = internal::FromWire(in.measured_pose());
    for (const w::Pose2D& p : in.horizon_poses()) m.horizon_poses.push_back(internal::FromWire(p));
    m.solve_time_ms = in.solve_time_ms();
    m.tick_time_ms = in.tick_time_ms();
    m.iterations = in.iterations();
    m.final_cost = in.final_cost();
    m.termination = static_cast<PlanTermination>(static_cast<uint32_t>(in.termination()));
    m.distance_to_goal_m = in.distance_to_goal_m();
    m.detail = in.detail();
    m.mocap_frame_number = in.mocap_frame_number();
    m.planner_started_at_ns = in.planner_started_at().time_ns();
    m.state_since_ns = in.state_since().time_ns();
    return m;
  }
};

}  // namespace internal

TeamCommandPublisher::TeamCommandPublisher(dds::Participant& participant,
                                           const std::vector<uint32_t>& robot_ids) {
  for (uint32_t id : robot_ids) {
    writers_[id] =
        std::make_unique<Publisher<RobotCommand>>(participant, TopicOptions{RobotCommandTopic(id)});
  }
}

bool TeamCommandPublisher::Publish(const RobotCommand& command) {
  const auto it = writers_.find(command.robot_id);
  return it != writers_.end() && it->second->Publish(command);
}

int TeamCommandPublisher::MatchedReaders(uint32_t robot_id) const {
  const auto it = writers_.find(robot_id);
  return it == writers_.end() ? 0 : it->second->MatchedReaders();
}

std::string TeamCommandPublisher::QosSummary() const {
  return writers_.empty() ? "(no robots)" : writers_.begin()->second->QosSummary();
}

struct TeamStatusSubscriber::Impl {
  std::atomic<uint64_t> misaddressed{0};
  std::map<uint32_t, std::unique_ptr<Subscriber<RobotStatus>>> readers;
};

TeamStatusSubscriber::TeamStatusSubscriber(dds::Participant& participant,
                                           const std::vector<uint32_t>& robot_ids,
                                           Subscriber<RobotStatus>::OnMessage on_message,
                                           const TeamStatusEvents& events)
    : impl_(std::make_unique<Impl>()) {
  for (uint32_t id : robot_ids) {
    dds::ReaderEvents reader_events;
    if (events.on_liveliness_changed) {
      reader_events.on_liveliness_changed = [id, f = events.on_liveliness_changed](int alive,
                                                                                   int not_alive) {
        f(id, alive, not_alive);
      };
    }
    Impl* impl = impl_.get();
    impl_->readers[id] = std::make_unique<Subscriber<RobotStatus>>(
        participant,
        [id, impl, on_message](const RobotStatus& s) {
          if (s.robot_id != id) {
            impl->misaddressed.fetch_add(1);
            return;
          }
          on_message(s);
        },
        TopicOptions{RobotStatusTopic(id)}, reader_events);
  }
}

TeamStatusSubscriber::~TeamStatusSubscriber() = default;

int TeamStatusSubscriber::MatchedWriters(uint32_t robot_id) const {
  const auto it = impl_->readers.find(robot_id);
  return it == impl_->readers.end() ? 0 : it->second->MatchedWriters();
}

std::string TeamStatusSubscriber::QosSummary() const {
  return impl_->readers.empty() ? "(no robots)" : impl_->readers.begin()->second->QosSummary();
}

uint64_t TeamStatusSubscriber::MisaddressedSamples() const { return impl_->misaddressed.load(); }

template class Publisher<RobotCommand>;
template class Publisher<RobotStatus>;
template class Publisher<MocapFrame>;
template class Publisher<PlanStatus>;
template class Subscriber<RobotCommand>;
template class Subscriber<RobotStatus>;
template class Subscriber<MocapFrame>;
template class Subscriber<PlanStatus>;

}  // namespace haul::msg
