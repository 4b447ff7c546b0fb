#pragma once
// Number arguments of the mocap_bridge command-line tools. Internal to mocap_bridge.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace haul::mocap {

// Reads `text` into `value`. Returns "" when it is a number in [lo, hi], else the error:
// "--speed: expected a number in 0..1000, got 'fast'".
inline std::string ParseNumberArg(const std::string& flag, const std::string& text, double lo,
                                  double hi, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0' && *value >= lo && *value <= hi) return "";
  char range[64];
  std::snprintf(range, sizeof(range), "%g..%g", lo, hi);
  return flag + ": expected a number in " + range + ", got '" + text + "'";
}

// The number, or `usage(error)` (which exits) when it is not one in [lo, hi].
inline double NumberOrUsage(const std::string& flag, const std::string& text, double lo, double hi,
                            void (*usage)(const std::string&)) {
  double v = 0.0;
  const std::string error = ParseNumberArg(flag, text, lo, hi, &v);
  if (!error.empty()) usage(error);
  return v;
}

}  // namespace haul::mocap
