#pragma once
// A kinematic stand-in for a team under a payload, for haul-planner's tests and benchmark: each
// robot integrates the twist of its latest command as its agent would (expired commands and
// STOP give zero), and the payload pose is the least-squares rigid fit of the formation to the
// robot positions. It produces the MocapFrame a bridge and the RobotStatus agents would publish.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "haul/common/team_config.h"
#include "haul/idl/messages.h"

namespace haul::planner::testing {

class TeamWorld {
 public:
  // Robots start at their configured offsets (formation: auto is (0, 0)) from `X_WP`, each with
  // heading X_WP.yaw_rad + robot_yaw_offset_rad.
  TeamWorld(const TeamConfig& config, const Pose2& X_WP, double robot_yaw_offset_rad = 0.0);

  // Takes a command for one of the robots (others ignored), as an agent does: older sequence
  // numbers and expired commands are dropped.
  void Apply(const msg::RobotCommand& command, int64_t wall_ns);
  // Moves every live robot by its current twist for dt_s (exact unicycle arc); a command that
  // has expired by wall_ns is zero.
  void Step(double dt_s, int64_t wall_ns);

  msg::MocapFrame Frame(int64_t received_ns);  // numbers frames 1, 2, ...
  msg::RobotStatus Status(uint32_t robot_id, int64_t wall_ns) const;

  Pose2 payload_W() const;
  const Pose2& robot_W(uint32_t robot_id) const { return robots_.at(robot_id).X_W; }
  void SetRobotPose(uint32_t robot_id, const Pose2& X_W) { robots_.at(robot_id).X_W = X_W; }
  // A lost robot no longer moves, stays where it is and no longer carries the payload.
  void Freeze(uint32_t robot_id) { robots_.at(robot_id).frozen = true; }
  void Unfreeze(uint32_t robot_id) { robots_.at(robot_id).frozen = false; }
  const std::vector<uint32_t>& ids() const { return ids_; }

 private:
  struct Robot {
    std::string body;
    Vec2 offset_P;
    Pose2 X_W;
    msg::RobotCommand command;
    bool has_command = false;
    bool frozen = false;
  };
  std::string payload_body_;
  std::vector<uint32_t> ids_;
  std::map<uint32_t, Robot> robots_;
  Pose2 last_payload_W_;
  uint64_t frame_number_ = 0;
};

}  // namespace haul::planner::testing
