#include "haul/idl/messages.h"

#include <cmath>
#include <string>
#include <utility>

namespace haul::msg {
namespace {

template <class E, size_t N>
const char* NameOf(const std::pair<E, const char*> (&table)[N], E value) {
  for (const auto& entry : table) {
    if (entry.first == value) return entry.second;
  }
  return "unknown";
}

template <class E, size_t N>
bool ValueOf(const std::pair<E, const char*> (&table)[N], const std::string& text, E* value) {
  for (const auto& entry : table) {
    if (text == entry.second) {
      *value = entry.first;
      return true;
    }
  }
  return false;
}

constexpr std::pair<RobotMode, const char*> kModeNames[] = {
    {RobotMode::kStop, "stop"}, {RobotMode::kPivot, "pivot"}, {RobotMode::kDrive, "drive"}};

constexpr std::pair<AgentState, const char*> kStateNames[] = {{AgentState::kStarting, "starting"},
                                                              {AgentState::kIdle, "idle"},
                                                              {AgentState::kActive, "active"},
                                                              {AgentState::kFault, "fault"},
                                                              {AgentState::kStopping, "stopping"}};

constexpr std::pair<PlanTermination, const char*> kTerminationNames[] = {
    {PlanTermination::kConverged, "converged"},
    {PlanTermination::kMaxIterations, "max_iterations"},
    {PlanTermination::kTimeBudget, "time_budget"},
    {PlanTermination::kFailed, "failed"},
    {PlanTermination::kGoalReached, "goal_reached"},
    {PlanTermination::kStopped, "stopped"}};

bool Known(RobotMode mode) { return std::string(ToString(mode)) != "unknown"; }
bool Known(AgentState state) { return std::string(ToString(state)) != "unknown"; }

}  // namespace

std::string RobotCommandTopic(uint32_t robot_id) {
  return "haul/robot/" + std::to_string(robot_id) + "/command";
}

std::string RobotStatusTopic(uint32_t robot_id) {
  return "haul/robot/" + std::to_string(robot_id) + "/status";
}

const char* ToString(RobotMode mode) { return NameOf(kModeNames, mode); }
const char* ToString(AgentState state) { return NameOf(kStateNames, state); }
const char* ToString(PlanTermination t) { return NameOf(kTerminationNames, t); }
bool FromString(const std::string& text, RobotMode* mode) {
  return ValueOf(kModeNames, text, mode);
}
bool FromString(const std::string& text, AgentState* state) {
  return ValueOf(kStateNames, text, state);
}
bool FromString(const std::string& text, PlanTermination* t) {
  return ValueOf(kTerminationNames, text, t);
}

std::string CheckRobotCommand(const RobotCommand& c) {
  if (!Known(c.mode))
    return "mode " + std::to_string(static_cast<uint32_t>(c.mode)) + " is unknown";
  if (!std::isfinite(c.twist.linear_mps)) return "twist.linear_mps is not finite";
  if (!std::isfinite(c.twist.angular_radps)) return "twist.angular_radps is not finite";
  if (!std::isfinite(c.target_heading_rad)) return "target_heading_rad is not finite";
  if (c.mode == RobotMode::kPivot && c.twist.linear_mps != 0.0) {
    return "pivot command with non-zero twist.linear_mps";
  }
  if (c.expires_ns <= c.created_at_ns) return "expires_ns is not after created_at";
  return "";
}

bool ReportsRobotFault(const RobotStatus& status) {
  constexpr uint32_t kNotRobotFaults = kFaultCommandStale | kFaultBadCommand;
  return status.state == AgentState::kFault || (status.fault_bits & ~kNotRobotFaults) != 0;
}

std::string CheckRobotStatus(const RobotStatus& s) {
  if (!Known(s.state))
    return "state " + std::to_string(static_cast<uint32_t>(s.state)) + " is unknown";
  if (!std::isfinite(s.left_wheel_radps)) return "left_wheel_radps is not finite";
  if (!std::isfinite(s.right_wheel_radps)) return "right_wheel_radps is not finite";
  if (!IsFinite(s.odom_pose)) return "odom_pose is not finite";
  return "";
}

}  // namespace haul::msg
