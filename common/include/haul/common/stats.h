#pragma once
// The small statistics every haul program prints: quantiles of measured times.

#include <vector>

namespace haul {

// The q-quantile (0 <= q <= 1) of `values` by nearest rank: the value at index round(q * (n - 1))
// of the sorted values (q = 0.5 the median, 1 the maximum). NaN when `values` is empty.
double Quantile(std::vector<double> values, double q);

}  // namespace haul
