#include "haul/common/bounds.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace haul {

std::string ShortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

bool InBound(double value, const Bound& bound) {
  return std::isfinite(value) && value >= bound.min && value <= bound.max;
}

std::string DescribeBound(const Bound& bound) {
  const std::string unit = bound.unit;
  const std::string range = ShortNumber(bound.min) + ".." + ShortNumber(bound.max);
  if (unit.empty()) return range;
  // A symbol ("m", "rad/s^2") follows the number; a phrase goes in parentheses.
  const bool phrase = unit.find(' ') != std::string::npos;
  return range + (phrase ? " (" + unit + ")" : " " + unit);
}

bool ParseBounded(const std::string& text, const Bound& bound, double* value, std::string* error) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0])) || *end != '\0' ||
      !InBound(v, bound)) {
    *error = "expected " + DescribeBound(bound) + ", got '" + text + "'";
    return false;
  }
  *value = v;
  return true;
}

std::string BoundError(double value, const Bound& bound) {
  if (InBound(value, bound)) return "";
  return "expected " + DescribeBound(bound) + ", got " + ShortNumber(value);
}

}  // namespace haul
