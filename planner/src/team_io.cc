#include "team_io.h"

#include <cstdio>
#include <thread>
#include <utility>

#include "haul/idl/topics.h"

namespace haul::planner {
namespace {

bool IsRos2(const RobotConfig& r) { return r.interface == RobotInterface::kRos2; }

std::string Joined(const std::vector<std::string>& topics) {
  std::string text;
  for (const std::string& t : topics) text += (text.empty() ? "" : ", ") + t;
  return text;
}

}  // namespace

InputStore::InputStore(const TeamConfig& config, const Clock& mono)
    : config_(config), mono_(mono), poses_(PoseBodies(config)) {}

void InputStore::OnMocap(const msg::MocapFrame& frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    inputs_.mocap = {true, frame, mono_.NowNs(), wall_.NowNs()};
    last_frame_ns_ = inputs_.mocap.received_ns;
  }
  frame_arrived_.notify_one();
}

void InputStore::OnStatus(const msg::RobotStatus& status) {
  const RobotConfig* robot = config_.FindRobot(status.robot_id);
  std::lock_guard<std::mutex> lock(mutex_);
  if (robot != nullptr && IsRos2(*robot)) {
    ++counts_.foreign_statuses;  // its liveness is its Odometry, whoever else speaks for it
    return;
  }
  if (!msg::CheckRobotStatus(status).empty()) {
    ++counts_.bad_statuses;  // counted, not used: a bad status ages like a missing one
    return;
  }
  inputs_.statuses[status.robot_id] = {status, mono_.NowNs()};
}

void InputStore::OnOdometry(const RobotConfig& robot, const msg::ros2::Odometry& odometry) {
  msg::RobotStatus status;
  const std::string problem = StatusFromOdometry(robot, odometry, &status);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!problem.empty()) {
    ++counts_.bad_odometry;
    counts_.last_problem = "Odometry of robot " + std::to_string(robot.id) + " on " +
                           msg::ros2::OdomTopic(robot.ros_namespace) + ": " + problem;
    return;
  }
  const int64_t now = mono_.NowNs();
  inputs_.statuses[robot.id] = {status, now};
  follow_[robot.id].OnOdometry({odometry.twist.twist.linear.x, odometry.twist.twist.angular.z},
                               now);
}

void InputStore::OnCommandSent(const msg::RobotCommand& command) {
  const msg::ros2::Twist t = TwistForCommand(command);
  std::lock_guard<std::mutex> lock(mutex_);
  follow_[command.robot_id].OnCommand({t.linear.x, t.angular.z}, mono_.NowNs());
}

void InputStore::OnPose(size_t body, const msg::ros2::PoseStamped& pose) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string problem;
    const int64_t now = mono_.NowNs();
    if (!poses_.Add(body, pose, now, &problem)) {
      ++counts_.bad_poses;
      counts_.last_problem = problem;
      return;
    }
    last_frame_ns_ = now;
  }
  frame_arrived_.notify_one();
}

void InputStore::WaitForFrame(std::chrono::steady_clock::time_point earliest,
                              std::chrono::steady_clock::time_point latest) const {
  // Frames are stamped on mono_, which is the steady clock in haul-planner (MonotonicClock): a
  // frame that arrived after `earliest` counts, even while this thread was still waking.
  const int64_t since_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(earliest.time_since_epoch()).count();
  std::this_thread::sleep_until(earliest);
  std::unique_lock<std::mutex> lock(mutex_);
  frame_arrived_.wait_until(lock, latest, [&] { return last_frame_ns_ > since_ns; });
}

void InputStore::SetCommandHeard(std::function<bool(uint32_t robot_id)> heard) {
  command_heard_ = std::move(heard);
}

OnlineInputs InputStore::Snapshot() const {
  OnlineInputs in;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    in = inputs_;
    const int64_t now = mono_.NowNs();
    if (config_.mocap.input == PoseSource::kRos2) {
      in.mocap = poses_.Snapshot(now, config_.planner.mocap_timeout_s);
    }
    for (const auto& [id, check] : follow_) {
      const auto it = in.statuses.find(id);
      if (it != in.statuses.end() && check.NotFollowing(now)) {
        it->second.status.state = msg::AgentState::kFault;
      }
    }
  }
  if (!command_heard_) return in;
  for (auto& [id, status] : in.statuses) {  // outside the lock: asks DDS
    const RobotConfig* robot = config_.FindRobot(id);
    if (robot != nullptr && IsRos2(*robot) && !command_heard_(id)) {
      status.status.state = msg::AgentState::kStarting;
    }
  }
  return in;
}

InputStore::Counts InputStore::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

class TeamLinks::Impl {
 public:
  Impl(dds::Participant& participant, const TeamConfig& config, InputStore* store) : store_(store) {
    std::vector<uint32_t> haul_ids;
    for (const RobotConfig& r : config.robots) {
      if (!IsRos2(r)) {
        haul_ids.push_back(r.id);
        continue;
      }
      msg::TopicOptions cmd_vel;
      cmd_vel.topic = msg::ros2::CmdVelTopic(r.ros_namespace);
      twists_.emplace(r.id,
                      std::make_unique<msg::Publisher<msg::ros2::Twist>>(participant, cmd_vel));
      twist_topics_.push_back(cmd_vel.topic);
      msg::TopicOptions odom;
      odom.topic = msg::ros2::OdomTopic(r.ros_namespace);
      odometry_.push_back(std::make_unique<msg::Subscriber<msg::ros2::Odometry>>(
          participant, [store, &r](const msg::ros2::Odometry& o) { store->OnOdometry(r, o); },
          odom));
      odometry_topics_.push_back(odom.topic);
    }
    if (!haul_ids.empty()) MakeHaulRobotLinks(participant, haul_ids, store);
    if (!twists_.empty()) {
      store->SetCommandHeard([this](uint32_t id) {
        const auto it = twists_.find(id);
        return it != twists_.end() && it->second->MatchedReaders() > 0;
      });
    }
    if (config.mocap.input == PoseSource::kBridge) {
      mocap_ = std::make_unique<msg::Subscriber<msg::MocapFrame>>(
          participant, [store](const msg::MocapFrame& f) { store->OnMocap(f); });
    } else {
      MakePoseReaders(participant, config, store);
    }
  }

  void Send(const std::vector<msg::RobotCommand>& commands) {
    for (const msg::RobotCommand& c : commands) {
      const auto it = twists_.find(c.robot_id);
      if (it != twists_.end()) {
        it->second->Publish(TwistForCommand(c));
        store_->OnCommandSent(c);
      } else if (commands_ != nullptr) {
        msg::RobotCommand stamped = c;
        stamped.latency.command_written_ns = wall_.NowNs();
        commands_->Publish(stamped);
      }
    }
  }

  uint64_t MisaddressedStatuses() const { return statuses_ ? statuses_->MisaddressedSamples() : 0; }

  std::vector<std::string> Describe() const {
    std::vector<std::string> lines;
    if (commands_) lines.push_back("command writer QoS: " + commands_->QosSummary());
    if (mocap_) lines.push_back("mocap reader QoS: " + mocap_->QosSummary());
    if (statuses_) lines.push_back("status reader QoS: " + statuses_->QosSummary());
    if (!twists_.empty()) {
      lines.push_back("ROS 2 cmd_vel writers (" + Joined(twist_topics_) +
                      ") QoS: " + twists_.begin()->second->QosSummary());
      lines.push_back("ROS 2 odom readers (" + Joined(odometry_topics_) +
                      ") QoS: " + odometry_.front()->QosSummary());
    }
    if (!poses_.empty()) {
      lines.push_back("ROS 2 pose readers (" + Joined(pose_topics_) +
                      ") QoS: " + poses_.front()->QosSummary());
    }
    return lines;
  }

 private:
  // One command and one status topic per haul robot (haul/robot/<id>/...).
  void MakeHaulRobotLinks(dds::Participant& participant, const std::vector<uint32_t>& ids,
                          InputStore* store) {
    commands_ = std::make_unique<msg::TeamCommandPublisher>(participant, ids);
    msg::TeamStatusEvents events;
    events.on_liveliness_changed = [](uint32_t id, int alive, int not_alive) {
      std::fprintf(stderr, "haul-planner: robot %u RobotStatus writers alive %d, not alive %d\n",
                   id, alive, not_alive);
    };
    statuses_ = std::make_unique<msg::TeamStatusSubscriber>(
        participant, ids, [store](const msg::RobotStatus& s) { store->OnStatus(s); }, events);
  }

  void MakePoseReaders(dds::Participant& participant, const TeamConfig& config, InputStore* store) {
    const std::vector<std::string> bodies = PoseBodies(config);
    for (size_t i = 0; i < bodies.size(); ++i) {
      msg::TopicOptions pose;
      pose.topic = msg::ros2::PoseTopic(config.mocap.ros_namespace, bodies[i]);
      poses_.push_back(std::make_unique<msg::Subscriber<msg::ros2::PoseStamped>>(
          participant, [store, i](const msg::ros2::PoseStamped& p) { store->OnPose(i, p); }, pose));
      pose_topics_.push_back(pose.topic);
    }
  }

  InputStore* store_;
  WallClock wall_;  // stamps command_written_ns (latency tracing)
  std::unique_ptr<msg::TeamCommandPublisher> commands_;
  std::unique_ptr<msg::TeamStatusSubscriber> statuses_;
  std::unique_ptr<msg::Subscriber<msg::MocapFrame>> mocap_;
  std::map<uint32_t, std::unique_ptr<msg::Publisher<msg::ros2::Twist>>> twists_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::ros2::Odometry>>> odometry_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::ros2::PoseStamped>>> poses_;
  std::vector<std::string> twist_topics_, odometry_topics_, pose_topics_;
};

TeamLinks::TeamLinks(dds::Participant& participant, const TeamConfig& config, InputStore* store)
    : impl_(std::make_unique<Impl>(participant, config, store)) {}

TeamLinks::~TeamLinks() = default;

void TeamLinks::Send(const std::vector<msg::RobotCommand>& commands) { impl_->Send(commands); }

std::vector<std::string> TeamLinks::Describe() const { return impl_->Describe(); }

uint64_t TeamLinks::MisaddressedStatuses() const { return impl_->MisaddressedStatuses(); }

}  // namespace haul::planner
