#pragma once
// haul-drill: what a drill watches while RunTeam plays the team and the faults: the team's
// DDS topics (Observer) and the CAN bus (BusRecorder). Both stamp what they see with the wall
// clock; RunDrill puts it on the simulator's time. Internal to haul_drill.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drill_measure.h"
#include "haul/can/can_bus.h"
#include "haul/common/team_config.h"
#include "haul/idl/topics.h"

namespace haul::bench::internal {

// What the drill sees on DDS: planner states, the planner's commands (only those an agent would
// take: the rogue's are not the planner's), agents' fault flags and mocap arrivals. Wall clock.
// The callbacks run on DDS threads; the accessors may be called from any thread.
class Observer {
 public:
  struct WallEvent {
    int64_t wall_ns;
    std::string source, what;
  };
  struct Tick {
    int64_t created_ns;
    std::map<uint32_t, bool> stop;
  };

  // Joins the team's domain as the team does and subscribes to its topics.
  explicit Observer(const TeamConfig& team);
  Observer(const Observer&) = delete;
  Observer& operator=(const Observer&) = delete;

  std::vector<WallEvent> events() const;
  std::vector<Tick> ticks() const;
  std::vector<int64_t> mocap() const;
  // The command counts of each robot's last status heard (none: no status heard).
  std::map<uint32_t, AgentCounts> agent_counts() const;

 private:
  static std::vector<uint32_t> RobotIds(const TeamConfig& team);
  static dds::ParticipantOptions Options(const TeamConfig& team);
  void OnPlan(const msg::PlanStatus& s);
  void OnCommand(const msg::RobotCommand& c);
  void OnStatus(const msg::RobotStatus& s);

  struct Agent {
    int64_t last_ns = 0;
    bool flags[3] = {false, false, false};
    msg::CommandCounts commands;
  };
  TeamConfig team_;
  mutable std::mutex mutex_;
  std::vector<WallEvent> events_;
  std::map<int64_t, std::map<uint32_t, bool>> ticks_;
  std::vector<int64_t> mocap_ns_;
  PlanStateChanges plan_states_;
  std::map<uint32_t, Agent> agents_;
  dds::Participant participant_;
  msg::Subscriber<msg::PlanStatus> plan_;
  msg::TeamStatusSubscriber status_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::RobotCommand>>> commands_;
  msg::Subscriber<msg::MocapFrame> mocap_;
};

// Every Set_Input_Vel on the bus, as one more node would hear it (an independent witness of
// what the agents command their controllers). Listens on its own thread until Stop.
class BusRecorder {
 public:
  // Opens the bus `spec` (haul::can); throws as can::OpenCanBus does.
  explicit BusRecorder(const std::string& spec);
  BusRecorder(const BusRecorder&) = delete;
  BusRecorder& operator=(const BusRecorder&) = delete;
  ~BusRecorder() { Stop(); }
  void Stop();

  struct Setpoint {
    int64_t wall_ns;
    uint32_t node;
    float vel;
  };
  const std::vector<Setpoint>& setpoints() const { return setpoints_; }  // after Stop
  uint64_t frames() const { return frames_; }

 private:
  void Run();
  std::unique_ptr<can::CanBus> bus_;
  std::atomic<bool> running_{true};
  std::thread thread_;
  std::vector<Setpoint> setpoints_;
  uint64_t frames_ = 0;
};

}  // namespace haul::bench::internal
