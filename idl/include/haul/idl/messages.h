#pragma once
// haul's DDS messages as plain C++ structs. They mirror idl/*.idl field for field (see the IDL
// files for units and frames); haul/idl/topics.h converts them to and from the generated
// types, which never appear in a public header.

#include <cstdint>
#include <string>
#include <vector>

#include "haul/common/se2.h"

namespace haul::msg {

// Topic names. Commands and statuses have one topic per robot, so that DDS Security can grant
// robot i's agent robot i's topics and nothing else (deploy/security/README.md); a sample's
// robot_id must still match its topic's robot, and readers drop one that does not.
std::string RobotCommandTopic(uint32_t robot_id);  // "haul/robot/<id>/command"
std::string RobotStatusTopic(uint32_t robot_id);   // "haul/robot/<id>/status"
inline constexpr const char* kMocapFrameTopic = "haul/mocap_frame";
inline constexpr const char* kPlanStatusTopic = "haul/plan_status";

enum class RobotMode : uint32_t { kStop = 0, kPivot = 1, kDrive = 2 };

// Wall-clock ns of a command's mocap frame and of the command, hop by hop (robot.idl
// LatencyStamps); 0: not known.
struct LatencyStamps {
  int64_t frame_received_ns = 0;    // the bridge received the mocap packet
  int64_t frame_written_ns = 0;     // the bridge wrote the MocapFrame to DDS
  int64_t planner_received_ns = 0;  // the planner's reader took the frame
  int64_t tick_start_ns = 0;        // the planner's tick that used it started
  int64_t command_written_ns = 0;   // the planner wrote the command to DDS
};

struct RobotCommand {
  uint32_t robot_id = 0;
  uint64_t sequence_number = 0;
  int64_t created_at_ns = 0;  // wall clock, ns since the Unix epoch
  RobotMode mode = RobotMode::kStop;
  Twist2 twist;                      // body frame
  double target_heading_rad = 0.0;   // world frame, for kPivot
  int64_t expires_ns = 0;            // wall clock; ignore the command after this
  uint64_t source_frame_number = 0;  // mocap frame it was computed from (latency tracing)
  LatencyStamps latency;             // tracing only: nothing acts on it
};

enum class AgentState : uint32_t {
  kStarting = 0,
  kIdle = 1,
  kActive = 2,
  kFault = 3,
  kStopping = 4
};

// Fault bits, as in robot.idl.
enum FaultBit : uint32_t {
  kFaultNone = 0,
  kFaultCommandStale = 1u << 0,
  kFaultCanBus = 1u << 1,
  kFaultLeftMotor = 1u << 2,
  kFaultRightMotor = 1u << 3,
  kFaultLeftSilent = 1u << 4,
  kFaultRightSilent = 1u << 5,
  kFaultBadCommand = 1u << 6,
  kFaultUnsafeSetpoint = 1u << 7,
};

// What one agent process did with the commands it heard since it started (robot.idl).
struct CommandCounts {
  uint64_t accepted = 0;
  uint64_t malformed = 0;
  uint64_t out_of_range = 0;
  uint64_t expired = 0;
  uint64_t out_of_sequence = 0;
  uint64_t other_robot = 0;
};

struct RobotStatus {
  uint32_t robot_id = 0;
  int64_t created_at_ns = 0;
  AgentState state = AgentState::kStarting;
  uint32_t fault_bits = kFaultNone;
  double left_wheel_radps = 0.0;
  double right_wheel_radps = 0.0;
  Pose2 odom_pose;
  uint64_t last_command_sequence = 0;
  int64_t command_age_ns = -1;  // -1: no command yet
  CommandCounts commands;
};

struct MocapRigidBody {
  int32_t id = 0;
  std::string name;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
  double mean_marker_error_m = 0.0;
  bool tracking_valid = false;
};

struct MocapFrame {
  uint64_t frame_number = 0;
  int64_t capture_time_ns = 0;
  int64_t received_time_ns = 0;  // the bridge received the packet (wall clock)
  int64_t written_time_ns = 0;   // the bridge wrote the message to DDS (wall clock)
  std::vector<MocapRigidBody> bodies;
};

enum class PlanTermination : uint32_t {
  kConverged = 0,
  kMaxIterations = 1,
  kTimeBudget = 2,
  kFailed = 3,
  kGoalReached = 4,
  kStopped = 5,
};

struct PlanStatus {
  int64_t created_at_ns = 0;
  uint32_t step = 0;
  uint32_t total_steps = 0;
  Pose2 measured_pose;
  std::vector<Pose2> horizon_poses;
  double solve_time_ms = 0.0;
  double tick_time_ms = 0.0;
  uint32_t iterations = 0;
  double final_cost = 0.0;
  PlanTermination termination = PlanTermination::kStopped;
  double distance_to_goal_m = 0.0;
  std::string detail;
  uint64_t mocap_frame_number = 0;  // mocap frame the last plan started from
  // Wall ns when this haul-planner process started: a new value is a restarted planner.
  int64_t planner_started_at_ns = 0;
  // Wall ns when the planner entered the state `detail` names (the tick that entered it).
  int64_t state_since_ns = 0;
};

// Enum names, one table each, for logs and tools ("stop", "pivot", "drive", ...).
const char* ToString(RobotMode mode);
const char* ToString(AgentState state);
const char* ToString(PlanTermination termination);
// False when `text` names no value.
bool FromString(const std::string& text, RobotMode* mode);
bool FromString(const std::string& text, AgentState* state);
bool FromString(const std::string& text, PlanTermination* termination);

// Checks a message received from the network before use. Returns an empty string when the
// message is usable, else what is wrong with it ("twist.linear_mps is NaN").
std::string CheckRobotCommand(const RobotCommand& command);
std::string CheckRobotStatus(const RobotStatus& status);

// True when the status says the robot itself failed: state kFault, or any fault bit but
// kFaultCommandStale and kFaultBadCommand. A stale or rejected command says nothing about the
// robot: the agent holds its wheels at zero (stale) or counts and ignores the command (bad:
// malformed, out of range, expired, another writer's).
bool ReportsRobotFault(const RobotStatus& status);

}  // namespace haul::msg
