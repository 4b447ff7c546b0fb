#pragma once
// The one way an enum meets its names: a table of {value, name} rows, read by NameOf / ValueOf.
// Config loaders (schema.h), flags and reports all use the table, so a name is spelled once:
//
//   inline constexpr NamedValue<RobotLossPolicy> kRobotLossPolicyNames[] = {
//       {RobotLossPolicy::kStop, "stop"}, {RobotLossPolicy::kReplan, "replan"}, ...};

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace haul {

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

// "a, b, c": every name of the table, in order.
template <typename Enum, size_t n>
std::string KnownNames(const NamedValue<Enum> (&table)[n]) {
  std::string known;
  for (const NamedValue<Enum>& row : table) known += (known.empty() ? "" : ", ") + std::string(row.name);
  return known;
}

// False when `name` is none of the table's.
template <typename Enum, size_t n>
bool FindValue(const NamedValue<Enum> (&table)[n], std::string_view name, Enum* value) {
  for (const NamedValue<Enum>& row : table) {
    if (name == row.name) {
      *value = row.value;
      return true;
    }
  }
  return false;
}

// Throws std::invalid_argument("unknown <what> '<name>' (known: ...)").
template <typename Enum, size_t n>
Enum ValueOf(const NamedValue<Enum> (&table)[n], std::string_view name, const char* what) {
  Enum value{};
  if (FindValue(table, name, &value)) return value;
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) +
                              "' (known: " + KnownNames(table) + ")");
}

}  // namespace haul
