#pragma once
// The first tier of checks (caller and file errors; broken invariants are haul/common/assert.h):
// small helpers for the IsValid(&error) functions of the planner, the simulation and the
// loaders, so that every message reads the same:
//   "<field> must be a finite number > 0, got <value>"
// The enum name tables ("unknown <what> '<name>' (known: a, b)") are haul/common/names.h.

#include <string>

namespace haul {

// Stores `message` in *error (if non-null) and returns false.
bool FailWith(std::string* error, const std::string& message);
// A number as people write it: -0.03, 1e-05, 8.
std::string FormatValue(double value);
// True when `value` is finite and > 0; else false with "<field> must be a finite number > 0,
// got <value>" in *error.
bool CheckPositive(const std::string& field, double value, std::string* error);
// The same for >= 0.
bool CheckNonNegative(const std::string& field, double value, std::string* error);

}  // namespace haul
