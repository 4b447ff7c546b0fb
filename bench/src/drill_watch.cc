// haul-drill: what a drill watches on DDS and on the CAN bus (drill_watch.h).
#include "drill_watch.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "haul/can/odrive_can_simple.h"

namespace haul::bench::internal {
namespace {

int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

Observer::Observer(const TeamConfig& team)
    : team_(team),
      participant_(Options(team)),
      plan_(participant_, [this](const msg::PlanStatus& s) { OnPlan(s); }),
      status_(participant_, RobotIds(team), [this](const msg::RobotStatus& s) { OnStatus(s); }),
      mocap_(participant_, [this](const msg::MocapFrame&) {
        std::lock_guard<std::mutex> lock(mutex_);
        mocap_ns_.push_back(WallNs());
      }) {
  // One command topic per robot (msg::RobotCommandTopic).
  for (const RobotConfig& r : team.robots) {
    commands_.push_back(std::make_unique<msg::Subscriber<msg::RobotCommand>>(
        participant_, [this](const msg::RobotCommand& c) { OnCommand(c); },
        msg::TopicOptions(msg::RobotCommandTopic(r.id))));
  }
}

std::vector<uint32_t> Observer::RobotIds(const TeamConfig& team) {
  std::vector<uint32_t> ids;
  for (const RobotConfig& r : team.robots) ids.push_back(r.id);
  return ids;
}

std::vector<Observer::WallEvent> Observer::events() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return events_;
}

std::vector<Observer::Tick> Observer::ticks() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Tick> out;
  for (const auto& [created, stop] : ticks_) out.push_back({created, stop});
  return out;
}

std::vector<int64_t> Observer::mocap() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return mocap_ns_;
}

std::map<uint32_t, AgentCounts> Observer::agent_counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<uint32_t, AgentCounts> out;
  for (const auto& [id, a] : agents_) out[id] = {true, a.commands};
  return out;
}

dds::ParticipantOptions Observer::Options(const TeamConfig& team) {
  dds::ParticipantOptions o;
  o.domain_id = team.dds.domain_id;
  o.profiles_file = team.dds.profiles_file;
  o.participant_profile = team.dds.participant_profile;  // discovers as the team does
  o.name = "haul-drill";
  return o;
}

void Observer::OnPlan(const msg::PlanStatus& s) {
  const std::string state = s.detail.substr(0, s.detail.find(':'));
  std::lock_guard<std::mutex> lock(mutex_);
  if (!plan_states_.Take(s.planner_started_at_ns, state)) return;
  // When the planner entered the state (its wall clock; the same host's), not when the drill
  // heard it: a restarted planner's first statuses may go out before the drill's reader has
  // matched its writer, and the first one heard can be a second later than the state's start.
  const int64_t at = s.state_since_ns > 0 ? s.state_since_ns : s.created_at_ns;
  events_.push_back({at, "planner", state});
  events_.push_back({at, "planner-detail", s.detail});
}

void Observer::OnCommand(const msg::RobotCommand& c) {
  const int64_t now = WallNs();
  const RobotConfig* r = team_.FindRobot(c.robot_id);
  if (r == nullptr || !msg::CheckRobotCommand(c).empty() || c.expires_ns <= now ||
      std::abs(c.twist.linear_mps) > r->max_linear_mps * (1 + 1e-9) ||
      std::abs(c.twist.angular_radps) > r->max_angular_radps * (1 + 1e-9)) {
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ticks_[c.created_at_ns][c.robot_id] = c.mode == msg::RobotMode::kStop;
}

void Observer::OnStatus(const msg::RobotStatus& s) {
  if (!msg::CheckRobotStatus(s).empty()) return;
  const int64_t now = WallNs();
  const bool flags[3] = {msg::ReportsRobotFault(s), (s.fault_bits & msg::kFaultCommandStale) != 0,
                         (s.fault_bits & msg::kFaultBadCommand) != 0};
  static const char* kNames[3] = {"fault", "stale", "bad_command"};
  const std::string source = "agent" + std::to_string(s.robot_id);
  std::lock_guard<std::mutex> lock(mutex_);
  Agent& a = agents_[s.robot_id];
  a.commands = s.commands;  // the latest agent process's counts
  if (a.last_ns > 0 && now - a.last_ns > 200000000) events_.push_back({now, source, "back"});
  a.last_ns = now;
  for (int k = 0; k < 3; ++k) {
    if (flags[k] && !a.flags[k]) {
      char bits[16];
      std::snprintf(bits, sizeof(bits), "0x%x", s.fault_bits);
      events_.push_back({now, source, kNames[k]});
      events_.push_back(
          {now, source + "-detail",
           std::string(kNames[k]) + ": state " + msg::ToString(s.state) + ", fault bits " + bits});
    }
    a.flags[k] = flags[k];
  }
}

BusRecorder::BusRecorder(const std::string& spec) {
  can::CanBusOptions o;
  o.error_frames = false;
  o.receive_buffer_bytes = 1 << 20;
  bus_ = can::OpenCanBus(spec, o);
  thread_ = std::thread([this] { Run(); });
}

void BusRecorder::Stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void BusRecorder::Run() {
  can::CanFrame f;
  while (running_) {
    if (bus_->Receive(&f, 20) != can::ReceiveResult::kFrame) continue;
    ++frames_;
    if (const auto v = can::odrive::DecodeSetInputVel(f)) {
      setpoints_.push_back({WallNs(), can::odrive::NodeOf(f.id), v->vel_rev_s});
    }
  }
}

}  // namespace haul::bench::internal
