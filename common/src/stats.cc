#include "haul/common/stats.h"

#include <algorithm>
#include <cmath>

namespace haul {

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  return values[static_cast<size_t>(at + 0.5)];
}

}  // namespace haul
