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

namespace haul::planner {

// Stores `message` in *error (if non-null) and returns false.
bool FailWith(std::string* error, const std::string& message);
// A number as people write it: -0.03, 1e-05, 8.
std::string FormatValue(double value);
bool CheckPositive(const std::string& field, double value, std::string* error);
bool CheckNonNegative(const std::string& field, double value, std::string* error);

template <typename Enum>
struct NamedValue {
  Enum value;
  const char* name;
};

template <typename Enum, size_t n>
std::string_view NameOf(const NamedValue<Enum> (&table)[n], Enum value) {
  for (const NamedValue<Enum>& row : table) {
    if (row.value == value) return row.name;
  }
  return "?";
}

// Throws std::invalid_argument("unknown <what> '<name>' (known: ...)").
template <typename Enum, size_t n>
Enum ValueOf(const NamedValue<Enum> (&table)[n], std::string_view name, const char* what) {
  std::string known;
  for (const NamedValue<Enum>& row : table) {
    if (name == row.name) return row.value;
    known += known.empty() ? row.name : std::string(", ") + row.name;
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) +
                              "' (known: " + known + ")");
}

}  // namespace haul::planner
