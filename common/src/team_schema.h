#pragma once
// The team file's schema, shared by the loader and the bounds check of team_config.cc.
// Internal to haul_common.

#include <string>

#include "haul/common/schema.h"
#include "haul/common/team_config.h"

namespace haul {

Schema<TeamConfig> TeamSchema();
Schema<RobotConfig> RobotSchema();

// A ROS 2 name of one or more tokens ("tb3_1", "lab/tb3_1"), as rcl accepts inside a topic
// name: letters, digits and '_', tokens separated by single '/', no token starting with a digit.
bool IsRosName(const std::string& text);

}  // namespace haul
