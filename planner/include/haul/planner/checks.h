#pragma once
// Small helpers shared by the IsValid(&error) functions and the enum name tables of the planner
// and the simulation, so every message reads the same:
//   "<field> must be a finite number > 0, got <value>"
//   "unknown <what> '<name>' (known: a, b)"

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "haul/common/names.h"

namespace haul::planner {

// Stores `message` in *error (if non-null) and returns false.
bool FailWith(std::string* error, const std::string& message);
// A number as people write it: -0.03, 1e-05, 8.
std::string FormatValue(double value);
bool CheckPositive(const std::string& field, double value, std::string* error);
bool CheckNonNegative(const std::string& field, double value, std::string* error);

// The enum name tables are common's (haul/common/names.h).
using haul::NamedValue;
using haul::NameOf;
using haul::ValueOf;

}  // namespace haul::planner
