#include "haul/common/checks.h"

#include <cmath>
#include <sstream>

namespace haul {

bool FailWith(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

std::string FormatValue(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

bool CheckPositive(const std::string& field, double value, std::string* error) {
  if (std::isfinite(value) && value > 0.0) return true;
  return FailWith(error, field + " must be a finite number > 0, got " + FormatValue(value));
}

bool CheckNonNegative(const std::string& field, double value, std::string* error) {
  if (std::isfinite(value) && value >= 0.0) return true;
  return FailWith(error, field + " must be a finite number >= 0, got " + FormatValue(value));
}

}  // namespace haul
